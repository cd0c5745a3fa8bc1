# dataset tests: one file per dataset/src file, label `dataset` (plus `sim` where episodes are
# simulated). Episodes use scenarios/dataset_ur10_pair.yaml: a few poses per session.
kinecal_test(ranges_test ranges_test.cc LIBS kinecal::dataset yaml-cpp LABELS "dataset;unit")
kinecal_test(sensor_noise_test sensor_noise_test.cc LIBS kinecal::dataset LABELS "dataset;unit")
kinecal_test(episode_test episode_test.cc LIBS kinecal::dataset LABELS "dataset;sim")
# These read the HDF5 file back with base's internal helpers (kinecal_base_h5); episode_h5_test
# tests dataset's private episode_h5.h.
foreach(name episode_h5 dataset)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::dataset kinecal::base_h5 LABELS "dataset;sim")
endforeach()
target_include_directories(episode_h5_test PRIVATE ${PROJECT_SOURCE_DIR}/dataset/src)
kinecal_test(coco_export_test coco_export_test.cc
             LIBS kinecal::dataset kinecal::base_h5 nlohmann_json::nlohmann_json LABELS "dataset;sim")
# The dataset read the way its users read it: Debian's python3-h5py (scripts/install-deps), with
# /usr/bin/python3, not whatever python3 comes first on PATH.
find_program(KINECAL_SYSTEM_PYTHON NAMES python3 PATHS /usr/bin NO_DEFAULT_PATH)
set(_h5py_result 1)
if(KINECAL_SYSTEM_PYTHON)
  execute_process(COMMAND ${KINECAL_SYSTEM_PYTHON} -c "import h5py, numpy"
                  RESULT_VARIABLE _h5py_result OUTPUT_QUIET ERROR_QUIET)
endif()
if(_h5py_result EQUAL 0)
  set(_images_flag)
  if(TARGET kinecal_render)
    set(_images_flag --images)
  endif()
  add_test(NAME read_dataset_test
           COMMAND ${KINECAL_SYSTEM_PYTHON} ${CMAKE_CURRENT_SOURCE_DIR}/read_dataset_test.py
                   --kinecal $<TARGET_FILE:kinecal>
                   --scenario ${PROJECT_SOURCE_DIR}/scenarios/dataset_ur10_pair.yaml
                   --workdir ${CMAKE_CURRENT_BINARY_DIR}/read_dataset_test ${_images_flag})
  set_tests_properties(read_dataset_test PROPERTIES LABELS "dataset;sim")
else()
  message(STATUS "/usr/bin/python3 with h5py not found (apt-get install python3-h5py): "
                 "skipping read_dataset_test")
endif()
