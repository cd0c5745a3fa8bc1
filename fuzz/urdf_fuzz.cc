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

// urdfdom 3.0 builds a URDF's links with shared pointers to their children; when it then rejects
// the file (say, two roots) after a joint made a link its own ancestor, its half-built model is
// a reference cycle it never frees. That leak is urdfdom's, out of kinecal's reach (a model it
// returns is released by RobotModel::FromUrdfString, see robot_model.cc), so it is suppressed.
extern "C" const char* __lsan_default_suppressions() { return "leak:urdf::parseURDF\n"; }

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::RobotModel::FromUrdfString(kinecal::fuzz::Text(data, size), "robot.urdf");
  });
}
