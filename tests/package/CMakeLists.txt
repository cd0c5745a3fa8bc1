# kinecal as other projects get it (ctest -L package; `slow`: each builds a project of its own,
# and the ASan build's libraries need the sanitizer's link flags a plain consumer lacks):
#  - package_install: `cmake --install` of this build tree into a scratch prefix, the installed
#    headers checked for private includes, `kinecal --version`, and tests/package/consumer built
#    with find_package(kinecal) against it and run (FK, a solve, a scenario when sim is there);
#  - package_subproject (only with -DKINECAL_TEST_SUBPROJECT=ON: it compiles core once more, 5 to
#    15 min on 2 shared cores): the same consumer with kinecal's source tree add_subdirectory()'d,
#    core only (-DKINECAL_BUILD_SIM=OFF), and no tests, benchmarks or install rules of kinecal's.
# The consumer is built with this build's compiler, launcher (ccache) and build type.
set(_consumer_args
  -DCMAKE_CXX_COMPILER=${CMAKE_CXX_COMPILER}
  -DCMAKE_BUILD_TYPE=${CMAKE_BUILD_TYPE})
if(CMAKE_CXX_COMPILER_LAUNCHER)
  list(APPEND _consumer_args -DCMAKE_CXX_COMPILER_LAUNCHER=${CMAKE_CXX_COMPILER_LAUNCHER})
endif()
set(_script ${CMAKE_CURRENT_SOURCE_DIR}/package_test.sh)
add_test(NAME package_install
  COMMAND ${_script} install ${PROJECT_BINARY_DIR} ${CMAKE_CURRENT_BINARY_DIR}/install ${_consumer_args})
set_tests_properties(package_install PROPERTIES
  LABELS "package;slow" ENVIRONMENT "CMAKE=${CMAKE_COMMAND}" TIMEOUT 600)
option(KINECAL_TEST_SUBPROJECT "ctest package_subproject: kinecal as a subproject (slow)" OFF)
if(KINECAL_TEST_SUBPROJECT)
  add_test(NAME package_subproject
    COMMAND ${_script} subproject ${PROJECT_SOURCE_DIR} ${CMAKE_CURRENT_BINARY_DIR}/subproject
            ${_consumer_args} -DKINECAL_BUILD_SIM=OFF -DKINECAL_WERROR=${KINECAL_WERROR})
  set_tests_properties(package_subproject PROPERTIES
    LABELS "package;slow" ENVIRONMENT "CMAKE=${CMAKE_COMMAND}" TIMEOUT 1800)
endif()
