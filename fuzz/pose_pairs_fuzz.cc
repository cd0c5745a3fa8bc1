// libFuzzer target: pose-pair CSV (`kinecal solve PAIRS.csv`, core/src/pose_pairs_io.cc).
#include "fuzz_target.h"
#include "kinecal/pose_pairs_io.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run(
      [&] { (void)kinecal::ParsePosePairsCsv(kinecal::fuzz::Text(data, size), "pairs.csv"); });
}
