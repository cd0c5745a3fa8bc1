# kinecal::core — SE(3) math, robot models from URDF, forward kinematics, solvers, the
# calibration pipeline and evaluation. Never depends on MuJoCo.
add_library(kinecal_core
  src/se3.cc
  src/robot_model.cc
  src/atomic_file.cc
  src/input_error.cc
  src/solver.cc
  src/pose_pairs_io.cc
  src/result_json.cc
  src/joint_log.cc
  src/log_merge.cc
  src/stationary_filter.cc
  src/pose_clustering.cc
  src/evaluation.cc
  src/pipeline_config.cc
  src/pipeline.cc
  src/text.cc
)
add_library(kinecal::core ALIAS kinecal_core)
target_include_directories(kinecal_core PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>)
target_link_libraries(kinecal_core
  PUBLIC Eigen3::Eigen nlohmann_json::nlohmann_json
  PRIVATE ${urdfdom_LIBRARIES} yaml-cpp kinecal_warnings)
target_include_directories(kinecal_core PRIVATE ${urdfdom_INCLUDE_DIRS})
