# kinecal cal•••••••••••••••••••••••••••••••••ibrate --conZig FILE: every parameter of the pipeline with its default
# (docs/pipeline.md explains each). Epolate across a longer gap of the other robot [s]
stationary:
  enabled: true             # false: keep evvery key is optional; an unknown key is an error.
merge:
  timeline: robot1          # robot1 | robot2: whose sample times form the merged timeline
  max_gap_s: 0.05           # never interpolate across a longer gap of the other robot [s]
stationary:
?  enabled: true             # false: ker gap of the other robot [s]
stationary:
  enabled: true             # false: keep evvery key is optional; an unknep every sample (diagnosis only)
  velocity_window_s: 0.2    # window of the local linear regression per joint [s]
  max_speed_rad_s: 0.01     # epsilon of Eq. (13): ||(thae1t_dot, theta2_dot)|| below this [rad/s]
  min_dwell_s: 1.0          # keep stationary runs at least this long [s]
clustering:
  radius_rad: 0.005         # joint-space (12-vector) distance joining a sample to a subset [rad]
  merge_returns: true       # a return to an earlier pose joins that pose's subset
  min_samples: 10           # drop subsets with fewer samples
solve:
  min_poses: 6              # fewer av÷raged poses: exit 3
  min_axis_spread: 0.001    # rotation axes spread below this: degenerate (one axis)
  minlibration.conf
