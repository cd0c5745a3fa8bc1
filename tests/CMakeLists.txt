include(GoogleTest)

# A small shared testing library: pose matchers and seeded synthetic data.
add_library(kinecal_testing INTERFACE)
target_include_directories(kinecal_testing INTERFACE ${CMAKE_CURRENT_SOURCE_DIR}/testing)
target_link_libraries(kinecal_testing INTERFACE kinecal::core GTest::gtest GTest::gtest_main)
target_compile_definitions(kinecal_testing INTERFACE
  KINECAL_SOURCE_DIR="${KINECAL_SOURCE_DIR}"
  KINECAL_SHARED_DIR="${KINECAL_SHARED_DIR}"
  KINECAL_CLI="$<TARGET_FILE:kinecal>")

# kinecal_test(<name> <source> [LIBS ...] [LABELS label]): one test executable per source file.
# One label per executable: gtest_discover_tests (CMake 3.25) writes a list of labels unescaped,
# so a second label would be read as a property name.
set(KINECAL_TEST_TMPDIR ${CMAKE_BINARY_DIR}/test-tmp)
file(MAKE_DIRECTORY ${KINECAL_TEST_TMPDIR})
function(kinecal_test name source)
  cmake_parse_arguments(KT "" "" "LIBS;LABELS" ${ARGN})
  list(LENGTH KT_LABELS label_count)
  if(label_count GREATER 1)
    message(FATAL_ERROR "kinecal_test(${name}): one label only, got ${KT_LABELS}")
  endif()
  add_executable(${name} ${source})
  target_link_libraries(${name} PRIVATE kinecal_testing kinecal_warnings ${KT_LIBS})
  if(NOT KT_LABELS)
    set(KT_LABELS unit)
  endif()
  # Scratch files under this build tree (::testing::TempDir() reads TEST_TMPDIR), so that two
  # build trees testing at once (worktrees, release and sanitizer builds) never share a directory.
  gtest_discover_tests(${name} PROPERTIES LABELS "${KT_LABELS}"
                       ENVIRONMENT "TEST_TMPDIR=${KINECAL_TEST_TMPDIR}" DISCOVERY_TIMEOUT 60)
endfunction()

add_subdirectory(testing)
add_subdirectory(core)
if(KINECAL_BUILD_SIM)
  add_subdirectory(sim)
  add_subdirectory(study)
  add_subdirectory(regression)
endif()
if(TARGET kinecal_render)
  add_subdirectory(render)
endif()
add_subdirectory(cli)
