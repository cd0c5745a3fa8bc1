# kinecal::base — the utilities that kinecal::study and kinecal::dataset share, so that the two are
# siblings: per-trial seeds (seed.h), overrides and sweeps of scenario keys (overrides.h), the
# worker pool (parallel.h) and the project version (version.h, generated). Builds on core only.
find_package(HDF5 REQUIRED COMPONENTS C)
configure_file(version.h.in ${CMAKE_CURRENT_BINARY_DIR}/include/kinecal/base/version.h @ONLY)
kinecal_library(base
  SOURCES
    src/seed.cc
    src/overrides.cc
    src/parallel.cc
  PUBLIC kinecal::core
  PRIVATE yaml-cpp Threads::Threads
)
# version.h is generated into the build tree (and installed beside the other headers).
target_include_directories(kinecal_base PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_BINARY_DIR}/include>)

# kinecal_base_h5 — internal: the helpers over HDF5's C API (h5/h5.h) that results.h5 (study) and
# the dataset file (dataset) are written with. Its header includes hdf5.h, so study and dataset
# link it PRIVATELY and no public header of kinecal carries HDF5's types.
add_library(kinecal_base_h5 STATIC h5/h5.cc)
add_library(kinecal::base_h5 ALIAS kinecal_base_h5)
# Installed (static) only as a link dependency of kinecal::study and kinecal::dataset; h5.h is not.
# HDF5 through FindHDF5's imported target (includes, definitions, libraries), which the installed
# kinecalConfig.cmake finds again instead of this machine's paths.
set_target_properties(kinecal_base_h5 PROPERTIES EXPORT_NAME base_h5)
target_include_directories(kinecal_base_h5 PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/h5>)
target_link_libraries(kinecal_base_h5 PUBLIC kinecal::core hdf5::hdf5
                      PRIVATE $<BUILD_INTERFACE:kinecal_warnings>)
