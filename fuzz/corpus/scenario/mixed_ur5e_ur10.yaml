name: mixed_ur5e_ur10
seed: 55
robots:
  - urdf: ur10.urdf
    base: {translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    q_seed_deg: [164, -87, 104, -18, 74, -90]
    deviations: {sigma_length_mm: 0.3, sigma_angle_mrad: 0.3}
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-5
      clock_offset_s: 0.0021
      latency_s: 0.005
      latency_jitter_s: 0.001
  - urdf: ur5e.urdf
    base: {translation_m: [1.15, 0, 0], rpy_deg: [0, 0, 180]}
    q_seed_deg: [158, -99, 97, 3, 68, 90]
    deviations: {sigma_length_mm: 0.3, sigma_angle_mrad: 0.3}
    damping: [6, 6, 4, 1.5, 1.5, 1.5]
    frictionloss: [5, 5, 4, 1.5, 1.5, 1.5]
    armature: [0.3, 0.3, 0.2, 0.03, 0.03, 0.03]
    sampling:
      rate_hz: 500
      encoder_noise_rad: 2.0e-5
      clock_offset_s: 0.0007
      latency_s: 0.002
      latency_jitter_s: 0.0005
coupler:
  file: destaco_tp30.yaml
  T_E1_E2: {translation_mm: [-0.94, -0.92, 25.82], rpy_deg: [-179.95, -0.15, -1.10]}
operator:
  home: {translation_m: [0.7, 0, 0.5], rpy_deg: [0, 90, 0]}
  calibration: 37
  evaluation: 21
  max_rotation_deg: 30
  min_rotation_deg: 10
  max_translation_m: 0.08
  move_s: 1.2
  hold_s: 0.2
  dwell_s: 0.8
pipeline:
  stationary: {min_dwell_s: 0.5}
