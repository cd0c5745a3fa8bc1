# kinecal calibrate --config FILE: every parameter of the pipeline with its default
# (docs/pipeline.md explains each). Every key is optional; an unknown key is an error.
merge:
  timeline: robot1          # robot1 | robot2: whose sample times form the merged timeline
  max_gap_s: 0.05           # never interpolate across a longer gap of the other robot [s]
stationary:
  enabled: true             # false: keep every sample (diagnosis only)
  velocity_window_s: 0.2    # window of the local linear regression per joint [s]
  max_speed_rad_s: 0.01     # epsilon of Eq. (13): ||(theta1_dot, theta2_dot)|| below this [rad/s]
  min_dwell_s: 1.0          # keep stationary runs at least this long [s]
clustering:
  radius_rad: 0.005         # joint-space (12-vector) distance joining a sample to a subset [rad]
  merge_returns: true       # a return to an earlier pose joins that pose's subset
  min_samples: 10           # drop subsets with fewer samples
solve:
  min_poses: 6              # fewer averaged poses: exit 3
  min_axis_spread: 0.001    # rotation axes spread below this: degenerate (one axis)
  min_rotation_rad: 0.001   # largest relative rotation below this: degenerate
  max_iterations: 50        # refined: iterations
# robot1:
#   calibration: calibration.conf   # UR calibration.conf of robot 1, relative to this file
# robot2:
#   calibration: calibration.conf
