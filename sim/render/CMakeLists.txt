# kinecal::render — offscreen pictures of the simulated cell (issue 5): MuJoCo's renderer in an
# OSMesa context, PNG files through libpng. A separate library so that kinecal::sim (and a
# simulation without --snapshots) never links or touches OpenGL. Like bench/sim_bench, it uses
# sim's private MuJoCo boundary (mj_convert.h, urdf_links.h) to load the very same scene.
add_library(kinecal_render
  src/image.cc
  src/png_io.cc
  src/camera.cc
  src/osmesa_context.cc
  src/scene_decor.cc
  src/cell_renderer.cc
  src/snapshots.cc
)
add_library(kinecal::render ALIAS kinecal_render)
target_include_directories(kinecal_render
  PUBLIC $<BUILD_INTERFACE:${CMAKE_CURRENT_SOURCE_DIR}/include>
  PRIVATE ${CMAKE_CURRENT_SOURCE_DIR}/src ${PROJECT_SOURCE_DIR}/sim/src)
target_link_libraries(kinecal_render
  PUBLIC kinecal::sim
  PRIVATE mujoco::mujoco kinecal::osmesa PNG::PNG yaml-cpp Threads::Threads kinecal_warnings)
