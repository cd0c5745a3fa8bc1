// libFuzzer target: UR RTDE recorder logs (`kinecal calibrate --log1`, core/src/joint_log.cc).
#include "fuzz_target.h"
#include "kinecal/joint_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run(
      [&] { (void)kinecal::ParseRtdeLog(kinecal::fuzz::Text(data, size), "robot1.csv"); });
}
