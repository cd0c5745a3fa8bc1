robot1:
  calibration: calibration.conf
robot2: {calibration: /abs/calibration.conf}
solve: {min_poses: 3}
