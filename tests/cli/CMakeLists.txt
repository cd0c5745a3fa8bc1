# End-to-end tests of the kinecal executable (exit codes, output files, stderr messages).
kinecal_test(cli_solve_test cli_solve_test.cc)
add_dependencies(cli_solve_test kinecal)
if(KINECAL_BUILD_SIM)
  kinecal_test(cli_simulate_test cli_simulate_test.cc LABELS sim)
  add_dependencies(cli_simulate_test kinecal)
endif()
