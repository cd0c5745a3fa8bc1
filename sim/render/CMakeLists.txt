# kinecal::render — offscreen pictures of the simulated cell (issue 5): MuJoCo's renderer in an
# OSMesa context, PNG files through libpng. A separate library so that kinecal::sim (and a
# simulation without --snapshots) never links or touches OpenGL. Like bench/sim_bench, it uses
# sim's internal MuJoCo boundary (kinecal_sim_mujoco: mj_convert.h, urdf_links.h) to load the
# very same scene.
kinecal_library(render
  SOURCES
    src/image.cc
    src/png_io.cc
    src/camera.cc
    src/labels.cc
    src/osmesa_context.cc
    src/scene_decor.cc
    src/gl_resources.cc
    src/cell_renderer.cc
    src/snapshots.cc
  PUBLIC kinecal::sim
  PRIVATE kinecal::sim_mujoco kinecal::osmesa PNG::PNG kinecal::yaml Threads::Threads
)
