# Continuous guidance (issue 18; docs/continuous.md): the paper's cell and error sources
# (scenarios/paper_ur10_pair.yaml, the same world), but the operator never stops: no hold and no
# dwell (each minimum-jerk move starts where the last ended), so the stationary filter finds no
# pose and the calibration comes from the moving samples. Robot 2's RTDE stream arrives 8 ms later
# than robot 1's (latency 13 ms against 5 ms: the logs' PC timestamps are 8 ms apart), which the
# pipeline estimates (pipeline.timing: estimate) before it uses the moving samples
# (pipeline.moving), weighted by their predicted error. 37 moves of 1.2 s: 44 s of guiding against
# the paper procedure's 81 s.
name: continuous_ur10_pair
seed: 2018
robots:
  - urdf: ../models/ur10/ur10.urdf
    base: {translation_m: [0, 0, 0], rpy_deg: [0, 0, 0]}
    q_seed_deg: [164, -87, 104, -18, 74, -90]
    deviations:
      sigma_a_mm: 0.3
      sigma_d_mm: 0.3
      sigma_theta_mrad: [0.4, 0.4, 0.4, 2, 2, 2]
      sigma_alpha_mrad: [0.4, 0.5, 5, 0.5, 2.5, 0]
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-5
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0.0013
      clock_drift_ppm: 20
      latency_s: 0.005
      latency_jitter_s: 0.001
      drop_probability: 0.001
  - urdf: ../models/ur10/ur10.urdf
    base: {translation_m: [1.4, 0, 0], rpy_deg: [0, 0, 180]}
    q_seed_deg: [164, -87, 104, -18, 74, 90]
    deviations:
      sigma_a_mm: 0.3
      sigma_d_mm: 0.3
      sigma_theta_mrad: [0.4, 0.4, 0.4, 2, 2, 2]
      sigma_alpha_mrad: [0.4, 0.5, 5, 0.5, 2.5, 0]
    sampling:
      rate_hz: 125
      encoder_noise_rad: 2.0e-5
      encoder_resolution_rad: 1.2e-6
      clock_offset_s: 0.0051
      clock_drift_ppm: -15
      latency_s: 0.013
      latency_jitter_s: 0.001
      drop_probability: 0.001
coupler:
  file: ../models/couplers/destaco_tp30.yaml
  # Gaspar et al. 2018, Table 1 (mean): translation in mm, fixed-axis xyz angles in degrees.
  T_E1_E2: {translation_mm: [-0.94, -0.92, 25.82], rpy_deg: [-179.95, -0.15, -1.10]}
operator:
  home: {translation_m: [0.7, 0, 0.5], rpy_deg: [0, 90, 0]}
  calibration: 37
  evaluation: 21
  max_rotation_deg: 75
  min_rotation_deg: 10
  max_translation_m: 0.15
  move_s: 1.2
  hold_s: 0
  dwell_s: 0
pipeline:
  stationary: {min_dwell_s: 0.5}
  timing: estimate
  moving: {enabled: true}
# Cameras for `kinecal render` and `--snapshots` (sim/render/include/kinecal/render/camera.h):
# orbit cameras in the world frame; azimuth 90 looks along +y, negative elevation looks down.
cameras:
  front: {lookat_m: [0.7, 0, 0.5], distance_m: 2.5, azimuth_deg: 90, elevation_deg: -10}
  top: {lookat_m: [0.7, 0, 0.2], distance_m: 3.2, azimuth_deg: 90, elevation_deg: -89}
  coupler: {lookat_body: r1_coupler, distance_m: 0.5, azimuth_deg: 130, elevation_deg: -25}
