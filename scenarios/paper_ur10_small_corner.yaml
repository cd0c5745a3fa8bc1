# The paper's cell as wave 1 modelled it (kept for comparison; docs/validation.md): the same two
# UR-10s, coupler, controllers and script as paper_ur10_pair.yaml, but DH deviations of 0.3 mm /
# 0.3 mrad on every parameter (the flange 1.1 mm / 0.06 deg off nominal: a tenth of a real arm's
# rotation error) and an operator who stays in a small corner of the joined workspace (+-35 deg,
# +-0.12 m around one home). Its Table 1 std is 5-15x below the paper's.
name: paper_ur10_small_corner
seed: 2018
# The paper's cell: `kinecal run` prints and writes its Table 1 beside this one's.
compare: gaspar2018_table1
robots:
  - urdf: ../models/ur10/ur10.urdf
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
  - urdf: ../models/ur10/ur10.urdf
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
# Cameras for `kinecal render` and `--snapshots` (sim/render/include/kinecal/render/camera.h):
# orbit cameras in the world frame; azimuth 90 looks along +y, negative elevation looks down.
cameras:
  front: {lookat_m: [0.7, 0, 0.5], distance_m: 2.5, azimuth_deg: 90, elevation_deg: -10}
  top: {lookat_m: [0.7, 0, 0.2], distance_m: 3.2, azimuth_deg: 90, elevation_deg: -89}
  coupler: {lookat_body: r1_coupler, distance_m: 0.5, azimuth_deg: 130, elevation_deg: -25}
