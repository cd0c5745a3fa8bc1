# The experiment of Gaspar et al. 2018: two UR-10 (CB3) arms facing each other 1.4 m apart, joined
# by a Destaco TP-30 tool changer pair whose true pose is the paper's Table 1 mean. An operator
# guides the coupled pair through 37 calibration and 21 evaluation poses in freedrive.
# Error sources of a real cell (docs/validation.md gives the source of each figure):
# - per-robot DH deviations in UR's calibration.conf form, sized so that the flange lands where a
#   real UR arm's does against its nominal model (kinecal deviations: 1.5 mm / 0.35 deg mean over
#   the joint space; a real UR5e against its factory calibration: 1.08 mm / 0.45 deg), largest in
#   the wrist and the elbow-to-wrist twist as in that arm's calibration file;
# - encoder noise, 125 Hz controllers on unsynchronised clocks, RTDE latency with jitter, drops.
# The operator moves the pair over a wide region of the joined workspace (up to 75 deg and
# +-0.15 m per axis from home, within joint limits, away from singularities and collisions);
# that extent is the one parameter fitted to Table 1 (docs/validation.md).
name: paper_ur10_pair
seed: 2018
# The paper's cell: `kinecal run` prints and writes its Table 1 beside this one's.
compare: gaspar2018_table1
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
  max_rotation_deg: 75
  min_rotation_deg: 10
  max_translation_m: 0.15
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
