# kinecal::sim — MuJoCo simulation of two weld-coupled robots (issue 4): scene generation from the
# URDF models, gravity-compensating controllers, the operator's virtual hand, encoder sampling and
# RTDE logs. MuJoCo types stay inside src/; the public headers use core types only.
kinecal_library(sim
  SOURCES
    src/mj_convert.cc
    src/urdf_links.cc
    src/scenario.cc
    src/scene.cc
    src/reach.cc
    src/pair_simulator.cc
    src/gravity_controller.cc
    src/operator.cc
    src/sampling.cc
    src/random.cc
    src/simulate.cc
    src/outputs.cc
    src/experiment.cc
  PUBLIC kinecal::core
  PRIVATE mujoco::mujoco kinecal::yaml ${urdfdom_LIBRARIES}
  PRIVATE_INCLUDES ${urdfdom_INCLUDE_DIRS}
)
