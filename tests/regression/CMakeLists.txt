# Regression of the filter and solver on the canned scenarios (ctest -L regression): each
# scenario with its default filter parameters, a shortened script and K = 3 trials, compared
# with tests/baselines/<name>.json (exit 5 = a figure worse than the baseline's tolerance).
# The output directory is cleared first so that a rerun does not resume stale trials.
# Regenerate the baselines after an intended change: scripts/update-baselines BUILD_DIR.
set(KINECAL_REGRESSION_ARGS
  --trials 3 --jobs 2 --no-plots --quiet
  --set operator.calibration=8 --set operator.evaluation=4
  --set operator.move_s=0.5 --set operator.hold_s=0.1)
string(REPLACE ";" " " _args "${KINECAL_REGRESSION_ARGS}")
foreach(name paper_ur10_pair paper_ur10_small_corner ideal noisy_encoders high_latency kinematic_errors)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME regression_${name}
    COMMAND sh -c "rm -rf '${_out}' && '$<TARGET_FILE:kinecal>' montecarlo '${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml' ${_args} --out '${_out}' --compare '${PROJECT_SOURCE_DIR}/tests/baselines/${name}.json'")
  set_tests_properties(regression_${name} PROPERTIES LABELS regression)
endforeach()

# The paper's Table 1 reproduced (docs/validation.md): 8 seeds of the full paper scenario
# (about 6 s on 2 cores); the median of each of the six std must lie within [1/3, 3] x the
# paper's figure (the issue's floor, [0.5, 2] x over 24 seeds, is checked by
# scripts/validate-paper --check; 8 seeds get a wider band for their wider medians).
find_package(Python3 COMPONENTS Interpreter)
if(Python3_Interpreter_FOUND)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/paper_table1)
  add_test(NAME regression_paper_table1
    COMMAND sh -c "rm -rf '${_out}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/scripts/validate-paper' --build '${PROJECT_BINARY_DIR}' --scenario '${PROJECT_SOURCE_DIR}/scenarios/paper_ur10_pair.yaml' --trials 8 --jobs 2 --out '${_out}' --check --band 0.333,3")
  set_tests_properties(regression_paper_table1 PROPERTIES LABELS regression)
  # The kinematic model's floors (docs/kinematic-calibration.md): 8 seeds of the paper scenario
  # (about 8 s on 2 cores); consistency >= 10x and flange-aligned accuracy >= 5x better than the
  # rigid model's, medians of the per-seed ratios (24 seeds: scripts/kinematic-study --check).
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/paper_kinematic)
  add_test(NAME regression_paper_kinematic
    COMMAND sh -c "rm -rf '${_out}' && '${Python3_EXECUTABLE}' '${PROJECT_SOURCE_DIR}/scripts/kinematic-study' --build '${PROJECT_BINARY_DIR}' --scenario '${PROJECT_SOURCE_DIR}/scenarios/paper_ur10_pair.yaml' --trials 8 --jobs 2 --only floors --out '${_out}' --check")
  set_tests_properties(regression_paper_kinematic PROPERTIES LABELS regression)
endif()
