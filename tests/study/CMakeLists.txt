# study tests: one file per study/src file, label `montecarlo`. Trials use a short scenario
# variant (study_testing.h) so the label runs in well under a minute.
foreach(name seed sweep trial_table summary budget compare progress report study)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::study LABELS montecarlo)
  target_include_directories(${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
find_package(HDF5 REQUIRED COMPONENTS C)
kinecal_test(results_h5_test results_h5_test.cc LIBS kinecal::study ${HDF5_C_LIBRARIES} LABELS montecarlo)
target_include_directories(results_h5_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
