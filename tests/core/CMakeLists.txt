# core tests: one file per core/src file
kinecal_test(se3_test se3_test.cc)
kinecal_test(robot_model_test robot_model_test.cc)
kinecal_test(solver_test solver_test.cc)
kinecal_test(pose_pairs_io_test pose_pairs_io_test.cc)
