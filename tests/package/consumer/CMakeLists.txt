# A project that uses kinecal as a user's would (tests/package/package_test.sh builds it):
#   installed:   cmake -S . -B b -DCMAKE_PREFIX_PATH=<prefix>          (find_package)
#   subproject:  cmake -S . -B b -DKINECAL_SOURCE_DIR=<kinecal source> (add_subdirectory)
# Either way it links kinecal::core, and kinecal::sim when there is one.
cmake_minimum_required(VERSION 3.22)
project(kinecal_consumer LANGUAGES CXX)

set(KINECAL_SOURCE_DIR "" CACHE PATH "kinecal's source tree to add_subdirectory() instead of find_package")
if(KINECAL_SOURCE_DIR)
  add_subdirectory(${KINECAL_SOURCE_DIR} kinecal)
else()
  find_package(kinecal 0.1 REQUIRED COMPONENTS core OPTIONAL_COMPONENTS sim)
  message(STATUS "kinecal ${kinecal_VERSION} from ${kinecal_DIR}; sim: ${kinecal_sim_FOUND}")
endif()

add_executable(kinecal_consumer main.cc)
set_target_properties(kinecal_consumer PROPERTIES CXX_STANDARD 17 CXX_STANDARD_REQUIRED ON)
target_compile_options(kinecal_consumer PRIVATE -Wall -Wextra)
target_link_libraries(kinecal_consumer PRIVATE kinecal::core)
if(TARGET kinecal::sim)
  target_link_libraries(kinecal_consumer PRIVATE kinecal::sim)
  target_compile_definitions(kinecal_consumer PRIVATE KINECAL_CONSUMER_SIM=1)
endif()
