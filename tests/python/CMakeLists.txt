# The Python module's tests (pytest, Debian's python3-pytest; label python): one test file per
# source file of python/, plus the example of docs/python.md, each run as one ctest test against
# the built module (PYTHONPATH=build/python) and the built CLI it is compared with.
if(NOT TARGET kinecal_python)
  return()
endif()
execute_process(COMMAND ${KINECAL_PYTHON_EXECUTABLE} -c "import pytest, numpy"
                RESULT_VARIABLE _kinecal_pytest_missing OUTPUT_QUIET ERROR_QUIET)
if(_kinecal_pytest_missing)
  message(WARNING "${KINECAL_PYTHON_EXECUTABLE} has no pytest or numpy (apt-get install "
                  "python3-pytest python3-numpy): skipping the Python tests")
  return()
endif()

# kinecal_python_test(<name> <file> LABELS ...)
function(kinecal_python_test name file)
  cmake_parse_arguments(KPT "" "" "LABELS" ${ARGN})
  add_test(NAME ${name}
           COMMAND ${KINECAL_PYTHON_EXECUTABLE} -m pytest -q -p no:cacheprovider
                   --basetemp=${CMAKE_CURRENT_BINARY_DIR}/${name}
                   --rootdir=${CMAKE_CURRENT_SOURCE_DIR} ${CMAKE_CURRENT_SOURCE_DIR}/${file})
  set_tests_properties(${name} PROPERTIES
    LABELS "python;${KPT_LABELS}"
    ENVIRONMENT "PYTHONPATH=${KINECAL_PYTHON_DIR};KINECAL_EXE=$<TARGET_FILE:kinecal>;KINECAL_SOURCE_DIR=${PROJECT_SOURCE_DIR};KINECAL_SHARED_DIR=${KINECAL_SHARED_DIR};PYTHONDONTWRITEBYTECODE=1")
endfunction()

kinecal_python_test(python_core_bindings test_core_bindings.py LABELS unit)
if(KINECAL_BUILD_SIM)
  kinecal_python_test(python_sim_bindings test_sim_bindings.py LABELS sim)
  execute_process(COMMAND ${KINECAL_PYTHON_EXECUTABLE} -c "import h5py"
                  RESULT_VARIABLE _kinecal_h5py_missing OUTPUT_QUIET ERROR_QUIET)
  if(NOT _kinecal_h5py_missing)
    kinecal_python_test(python_dataset test_dataset.py LABELS dataset)
    kinecal_python_test(python_docs_example test_docs_python.py LABELS docs)
  endif()
endif()
