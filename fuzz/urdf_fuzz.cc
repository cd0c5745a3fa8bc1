// libFuzzer target: URDF robot models through urdfdom (`--robot1`, `fk --urdf`, scenarios;
// core/src/robot_model.cc), with the default chain base -> tool0.
#include <console_bridge/console.h>

#include "fuzz_target.h"
#include "kinecal/robot_model.h"

// urdfdom reports every parse error through console_bridge: silenced, or printing dominates.
extern "C" int LLVMFuzzerInitialize(int*, char***) {
  console_bridge::setLogLevel(console_bridge::CONSOLE_BRIDGE_LOG_NONE);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::RobotModel::FromUrdfString(kinecal::fuzz::Text(data, size), "robot.urdf");
  });
}
