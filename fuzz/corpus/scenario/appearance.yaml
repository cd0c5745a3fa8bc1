name: dataset_ur10_pair
seed: 7
robots:
  - urdf: ur10.urdf
    base: {translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    q_seed_deg: [164, -87, 104, -18, 74, -90]
    deviations: {sigma_length_mm: 0.3, sigma_angle_mrad: 0.3}
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-5
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0.0013
      clock_drift_ppm: 20
      latency_s: 0.005
      latency_jitter_s: 0.001
      drop_probability: 0.001
  - urdf: ur10.urdf
    base: {translation_m: [1.4, 0, 0], rpy_deg: [0, 0, 180]}
    q_seed_deg: [164, -87, 104, -18, 74, 90]
    deviations: {sigma_length_mm: 0.3, sigma_angle_mrad: 0.3}
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-5
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0.0051
      clock_drift_ppm: -15
      latency_s: 0.005
      latency_jitter_s: 0.001
      drop_probability: 0.001
coupler:
  file: destaco_tp30.yaml
  T_E1_E2: {translation_mm: [-0.94, -0.92, 25.82], rpy_deg: [-179.95, -0.15, -1.10]}
operator:
  home: {translation_m: [0.7, 0, 0.5], rpy_deg: [0, 90, 0]}
  calibration: 6
  evaluation: 3
  max_rotation_deg: 35
  min_rotation_deg: 10
  max_translation_m: 0.12
  move_s: 1.2
  hold_s: 0.2
  dwell_s: 0.8
pipeline:
  stationary: {min_dwell_s: 0.5}
cameras:
  front: {lookat_m: [0.7, 0, 0.5], distance_m: 2.5, azimuth_deg: 90, elevation_deg: -10}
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
appearance:
  light: {direction: [0.15, 0.45, -1], diffuse: 0.55, shadows: false}
  floor: {rgba: [1, 1, 1, 1]}
  links: {rgba: [0.80, 0.81, 0.82, 1]}
  sensor: {rgb_noise_sigma: 1.0, depth_noise_sigma_m: 0.001}
  distractors:
    - {shape: box, size_m: [0.4, 0.3, 0.5], position_m: [0.7, 1.6, 0.25], rgba: [0.2, 0.4, 0.7, 1]}
    - {shape: sphere, size_m: [0.12], position_m: [-0.8, -1.2, 0.12], rgba: [0.8, 0.6, 0.1, 1]}
