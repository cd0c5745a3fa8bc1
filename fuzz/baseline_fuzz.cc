// libFuzzer target: baseline JSON (`kinecal montecarlo --compare FILE`, study/src/compare.cc).
#include "fuzz_target.h"
#include "kinecal/study/compare.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::study::ParseBaselineText(kinecal::fuzz::Text(data, size), "baseline.json");
  });
}
