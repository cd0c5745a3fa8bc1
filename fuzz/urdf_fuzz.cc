// libFuzzer target: URDF robot models through urdfdom (`--robot1`, `fk --urdf`, scenarios;
// core/src/robot_model.cc), with the default chain base -> tool0.
#include "fuzz_target.h"
#include "kinecal/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::RobotModel::FromUrdfString(kinecal::fuzz::Text(data, size), "robot.urdf");
  });
}
