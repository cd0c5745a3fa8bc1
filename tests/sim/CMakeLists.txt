# sim tests: one file per sim/src file, label `sim`. Short scenario variants keep the suite fast.
foreach(name random scenario scene reach pair_simulator gravity_controller operator sampling
        simulate outputs experiment)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::sim LABELS sim)
endforeach()
# Tests of sim's private MuJoCo boundary files.
foreach(name mj_convert urdf_links)
  kinecal_test(${name}_test ${name}_test.cc LIBS kinecal::sim mujoco::mujoco LABELS sim)
  target_include_directories(${name}_test PRIVATE ${PROJECT_SOURCE_DIR}/sim/src ${urdfdom_INCLUDE_DIRS})
endforeach()
