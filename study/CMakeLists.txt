# kinecal::study — Monte Carlo studies over simulated experiments (issue 6): sweeps over scenario
# keys, per-trial seeds, a thread pool, the resumable trial table (CSV, HDF5), summaries, the
# report with gnuplot plots, the error budget, baselines, shards. Builds on kinecal::sim; core
# stays free of it.
find_package(HDF5 REQUIRED COMPONENTS C)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/kinecal/study/version.h @ONLY)
kinecal_library(study
  SOURCES
    src/seed.cc
    src/sweep.cc
    src/trial_table.cc
    src/h5.cc
    src/results_h5.cc
    src/parallel.cc
    src/summary.cc
    src/budget.cc
    src/compare.cc
    src/progress.cc
    src/report.cc
    src/study.cc
  PUBLIC kinecal::sim kinecal::core nlohmann_json::nlohmann_json
  PRIVATE yaml-cpp ${HDF5_C_LIBRARIES} Threads::Threads
)
# version.h is generated into the build tree.
target_include_directories(kinecal_study PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)
target_include_directories(kinecal_study SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(kinecal_study PRIVATE ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
