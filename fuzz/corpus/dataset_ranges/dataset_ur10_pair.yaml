dataset:
  ranges:
    robots.1.base.translation_m: {uniform: [[1.35, -0.05, 0], [1.45, 0.05, 0]]}
    robots.1.base.rpy_deg: {uniform: [[0, 0, 177], [0, 0, 183]]}
    coupler.T_E1_E2.translation_mm: {uniform: [[-2, -2, 24.8], [0, 0, 26.8]]}
    coupler.T_E1_E2.rpy_deg: {uniform: [[-180.5, -0.5, -2.0], [-179.5, 0.5, 0.0]]}
    robots.*.sampling.encoder_noise_rad: {uniform: [0, 1.0e-4]}
    robots.0.sampling.latency_s: {uniform: [0.002, 0.012]}
    robots.1.sampling.latency_s: {uniform: [0.002, 0.012]}
    robots.0.sampling.clock_offset_s: {uniform: [-0.01, 0.01]}
    robots.1.sampling.clock_offset_s: {uniform: [-0.01, 0.01]}
    robots.*.deviations.sigma_length_mm: {uniform: [0, 1]}
    robots.*.deviations.sigma_angle_mrad: {uniform: [0, 1]}
    operator.calibration: {choice: [5, 6, 7]}
  images: {cameras: [front], size: [160, 120]}
