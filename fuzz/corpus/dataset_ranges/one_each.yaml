dataset:
  ranges:
    robots.1.base.translation_m: {uniform: [[1.35, -0.05, 0], [1.45, 0.05, 0]]}
    robots.*.sampling.latency_s: {uniform: [0.002, 0.012]}
    operator.calibration: {choice: [4, 5]}
  images: {cameras: [front], size: [160, 120]}
