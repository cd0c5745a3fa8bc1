# study tests: one file per study/src file, label `montecarlo`. Trials use a short scenario
# variant (study_testing.h) so the label runs in well under a minute.
foreach(name trial_table summary budget compare progress report shard enough_data timing_study)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::study LABELS montecarlo)
  target_include_directories(${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
endforeach()
# These read results.h5 back (h5_testing.h).
find_package(HDF5 REQUIRED COMPONENTS C)
foreach(name results_h5 study)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::study ${HDF5_C_LIBRARIES} LABELS montecarlo)
  target_include_directories(${name}_test PRIVATE ${CMAKE_CURRENT_SOURCE_DIR})
  target_include_directories(${name}_test SYSTEM PRIVATE ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
endforeach()
