# One error source turned up: encoder noise 2e-4 rad per joint (10x the paper scenario).
# Exact kinematics, synchronous clocks, no latency.
name: noisy_encoders
seed: 11
robots:
  - urdf: ../models/ur10/ur10.urdf
    base: {translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    q_seed_deg: [164, -87, 104, -18, 74, -90]
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-4
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0
      clock_drift_ppm: 0
      latency_s: 0
      latency_jitter_s: 0
      drop_probability: 0
  - urdf: ../models/ur10/ur10.urdf
    base: {translation_m: [1.4, 0, 0], rpy_deg: [0, 0, 180]}
    q_seed_deg: [164, -87, 104, -18, 74, 90]
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-4
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0
      clock_drift_ppm: 0
      latency_s: 0
      latency_jitter_s: 0
      drop_probability: 0
coupler:
  file: ../models/couplers/destaco_tp30.yaml
  # Gaspar et al. 2018, Table 1 (mean): translation in mm, fixed-axis xyz angles in degrees.
  T_E1_E2: {translation_mm: [-0.94, -0.92, 25.82], rpy_deg: [-179.95, -0.15, -1.10]}
operator:
  home: {translation_m: [0.7, 0, 0.5], rpy_deg: [0, 90, 0]}
  calibration: 37
  evaluation: 21
  max_rotation_deg: 35
  min_rotation_deg: 10
  max_translation_m: 0.12
  move_s: 1.2
  hold_s: 0.2
  dwell_s: 0.8
pipeline:
  stationary: {min_dwell_s: 0.5}
  # The noise model the covariance (and the "enough data" notifier) assumes: these encoders'.
  model: {joint_noise_rad: 2.0e-4}
