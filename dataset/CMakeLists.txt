# kinecal::dataset — training datasets (issue 7): episodes of a scenario with parameters drawn
# from its `dataset:` ranges, ground-truth and pipeline labels, optional pictures, written to one
# HDF5 file (docs/dataset.md). Builds on kinecal::sim and kinecal::study (seeds, overrides,
# worker pool, HDF5 helpers); pictures need kinecal::render.
find_package(HDF5 REQUIRED COMPONENTS C)
kinecal_library(dataset
  SOURCES
    src/ranges.cc
    src/episode.cc
    src/episode_h5.cc
    src/dataset.cc
  PUBLIC kinecal::study kinecal::sim kinecal::core ${HDF5_C_LIBRARIES}
  PRIVATE kinecal::yaml nlohmann_json::nlohmann_json Threads::Threads
)
# episode_h5.h takes hid_t: users of it need HDF5's headers too.
target_include_directories(kinecal_dataset SYSTEM PUBLIC ${HDF5_C_INCLUDE_DIRS} ${HDF5_INCLUDE_DIRS})
target_compile_definitions(kinecal_dataset PUBLIC ${HDF5_C_DEFINITIONS} ${HDF5_DEFINITIONS})
if(TARGET kinecal_render)
  target_link_libraries(kinecal_dataset PRIVATE kinecal::render)
  target_compile_definitions(kinecal_dataset PRIVATE KINECAL_DATASET_HAVE_RENDER=1)
endif()
