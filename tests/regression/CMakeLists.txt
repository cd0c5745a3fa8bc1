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
foreach(name paper_ur10_pair ideal noisy_encoders high_latency kinematic_errors)
  set(_out ${CMAKE_CURRENT_BINARY_DIR}/${name})
  add_test(NAME regression_${name}
    COMMAND sh -c "rm -rf '${_out}' && '$<TARGET_FILE:kinecal>' montecarlo '${PROJECT_SOURCE_DIR}/scenarios/${name}.yaml' ${_args} --out '${_out}' --compare '${PROJECT_SOURCE_DIR}/tests/baselines/${name}.json'")
  set_tests_properties(regression_${name} PROPERTIES LABELS regression)
endforeach()
