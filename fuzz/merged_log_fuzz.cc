// libFuzzer target: merged A_Raw logs (`kinecal calibrate --log`, core/src/joint_log.cc).
#include "fuzz_target.h"
#include "kinecal/joint_log.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run(
      [&] { (void)kinecal::ParseMergedLog(kinecal::fuzz::Text(data, size), "merged.csv"); });
}
