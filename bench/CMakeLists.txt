# solver and tool benchmarks
# Benchmarks (Google Benchmark).
if(KINECAL_BUILD_SIM)
  add_executable(sim_bench sim_bench.cc)
  target_link_libraries(sim_bench PRIVATE kinecal::sim mujoco::mujoco benchmark::benchmark kinecal_warnings)
  target_compile_definitions(sim_bench PRIVATE KINECAL_SOURCE_DIR="${KINECAL_SOURCE_DIR}")
  # The bare loop uses sim's private MuJoCo loader, to run the very same model.
  target_include_directories(sim_bench PRIVATE ${PROJECT_SOURCE_DIR}/sim/src)
endif()
