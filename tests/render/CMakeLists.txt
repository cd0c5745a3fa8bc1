# Render tests: one file per sim/render/src file, label `render` (ctest -L render). They draw
# small pictures (160x120) in an OSMesa context: headless, no GPU needed.
foreach(name image png_io camera cell_renderer snapshots labels)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::render kinecal::sim LABELS render)
endforeach()
# Tests of the renderer's private files (they see render's src/ and sim's MuJoCo boundary).
foreach(name osmesa_context scene_decor gl_resources)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::render kinecal::sim kinecal::sim_mujoco
               kinecal::osmesa LABELS render)
  target_include_directories(${name}_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/render/src)
endforeach()
