# libFuzzer targets, one per parser of a user's file (docs/fuzzing.md). Configured only with
# -DKINECAL_FUZZ=ON and clang; the libraries they link are instrumented by the top-level file.
# kinecal_fuzz_target(<name> [LIBS ...]): fuzz/<name>_fuzz.cc -> executable <name>_fuzz.
add_custom_target(fuzz_targets)
function(kinecal_fuzz_target name)
  cmake_parse_arguments(KF "" "" "LIBS" ${ARGN})
  add_executable(${name}_fuzz ${name}_fuzz.cc)
  target_link_libraries(${name}_fuzz PRIVATE ${KF_LIBS} kinecal_warnings)
  target_link_options(${name}_fuzz PRIVATE -fsanitize=fuzzer)
  add_dependencies(fuzz_targets ${name}_fuzz)
endfunction()

# The scenario targets read their models from here: the input cannot name other files (see
# scenario_fuzz.h), so the shipped models are copied under plain names.
set(KINECAL_FUZZ_MODELS ${CMAKE_CURRENT_BINARY_DIR}/models)
file(MAKE_DIRECTORY ${KINECAL_FUZZ_MODELS})
configure_file(${PROJECT_SOURCE_DIR}/models/ur10/ur10.urdf ${KINECAL_FUZZ_MODELS}/ur10.urdf COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/models/ur5e/ur5e.urdf ${KINECAL_FUZZ_MODELS}/ur5e.urdf COPYONLY)
configure_file(${PROJECT_SOURCE_DIR}/models/couplers/destaco_tp30.yaml
               ${KINECAL_FUZZ_MODELS}/destaco_tp30.yaml COPYONLY)

kinecal_fuzz_target(pose_pairs LIBS kinecal::core)
kinecal_fuzz_target(rtde_log LIBS kinecal::core)
kinecal_fuzz_target(merged_log LIBS kinecal::core)
kinecal_fuzz_target(pipeline_config LIBS kinecal::core)
kinecal_fuzz_target(urdf LIBS kinecal::core ${urdfdom_LIBRARIES})  # console_bridge, to silence it
kinecal_fuzz_target(ur_calibration LIBS kinecal::core)
if(TARGET kinecal_sim)  # MuJoCo found (the scenario loader needs it only to link)
  kinecal_fuzz_target(scenario LIBS kinecal::sim)
  kinecal_fuzz_target(dataset_ranges LIBS kinecal::dataset)
  kinecal_fuzz_target(baseline LIBS kinecal::study)
  kinecal_fuzz_target(trial_table LIBS kinecal::study)
  foreach(t scenario dataset_ranges)
    target_compile_definitions(${t}_fuzz PRIVATE KINECAL_FUZZ_MODELS="${KINECAL_FUZZ_MODELS}")
  endforeach()
endif()
