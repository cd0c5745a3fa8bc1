# dataset_ur10_pair.yaml with labels for vision beside every picture (docs/dataset.md, "Labels"):
# depth, per-link segmentation and the keypoints of both arms, from two cameras whose poses and
# fields of view are drawn per episode, in a cell whose look is drawn per episode too (lighting,
# shadows, floor and link colours, sensor noise, two distractor objects: "Varied looks"). For learning to find the robots' bases in a picture
# (markerless camera-to-robot pose estimation) and the base-to-base transform from one image.
name: dataset_ur10_vision
seed: 7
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
  oblique: {lookat_m: [0.7, 0, 0.4], distance_m: 2.8, azimuth_deg: 130, elevation_deg: -30}
# How the cell looks in the pictures (docs/dataset.md, "Varied looks"); never the physics. The
# distractors stand further from both bases than a UR10 reaches (1.3 m).
appearance:
  light: {direction: [0.15, 0.45, -1], diffuse: 0.55, shadows: false}
  floor: {rgba: [1, 1, 1, 1]}
  links: {rgba: [0.80, 0.81, 0.82, 1]}
  sensor: {rgb_noise_sigma: 1.0, depth_noise_sigma_m: 0.001}
  distractors:
    - {shape: box, size_m: [0.4, 0.3, 0.5], position_m: [0.7, 1.6, 0.25], rgba: [0.2, 0.4, 0.7, 1]}
    - {shape: sphere, size_m: [0.12], position_m: [-0.8, -1.2, 0.12], rgba: [0.8, 0.6, 0.1, 1]}
dataset:
  ranges:
    # The look varies per episode (domain randomisation of lighting, colours, noise, clutter).
    appearance.light.direction: {uniform: [[-0.6, -0.6, -1], [0.6, 0.6, -0.5]]}
    appearance.light.diffuse: {uniform: [0.3, 0.8]}
    appearance.light.headlight_diffuse: {uniform: [0.25, 0.6]}
    appearance.light.headlight_ambient: {uniform: [0.15, 0.4]}
    appearance.light.shadows: {choice: [true, false]}
    appearance.floor.rgba: {uniform: [[0.6, 0.6, 0.6, 1], [1, 1, 1, 1]]}
    appearance.links.rgba: {uniform: [[0.5, 0.5, 0.5, 1], [1, 1, 1, 1]]}
    appearance.sensor.rgb_noise_sigma: {uniform: [0, 3]}
    appearance.sensor.depth_noise_sigma_m: {uniform: [0, 0.003]}
    appearance.distractors.0.position_m: {uniform: [[0.2, 1.5, 0.25], [1.2, 1.9, 0.25]]}
    appearance.distractors.1.rgba: {uniform: [[0, 0, 0, 1], [1, 1, 1, 1]]}
    # The cameras' poses and fields of view vary per episode (domain randomisation of the
    # view), within bounds that keep both arms in the picture.
    cameras.front.lookat_m: {uniform: [[0.6, -0.1, 0.4], [0.8, 0.1, 0.6]]}
    cameras.front.azimuth_deg: {uniform: [70, 110]}
    cameras.front.elevation_deg: {uniform: [-25, -5]}
    cameras.front.distance_m: {uniform: [2.3, 2.9]}
    cameras.front.fovy_deg: {uniform: [40, 50]}
    cameras.oblique.azimuth_deg: {uniform: [115, 150]}
    cameras.oblique.elevation_deg: {uniform: [-40, -20]}
    # Per component: robot 2's base moves +-5 cm in x and y about the paper's 1.4 m.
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
  images: {cameras: [front, oblique], size: [160, 120], labels: [depth, segmentation, keypoints]}
