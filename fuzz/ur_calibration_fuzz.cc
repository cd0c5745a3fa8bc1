// libFuzzer target: UR calibration.conf (`fk --calibration`, pipeline `robotN.calibration`;
// core/src/robot_model.cc).
#include "fuzz_target.h"
#include "kinecal/robot_model.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::ParseUrCalibration(kinecal::fuzz::Text(data, size), "calibration.conf");
  });
}
