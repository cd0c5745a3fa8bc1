// libFuzzer target: pipeline config YAML (`kinecal calibrate --config`,
// core/src/pipeline_config.cc).
#include "fuzz_target.h"
#include "kinecal/pipeline_config.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return kinecal::fuzz::Run([&] {
    (void)kinecal::ParsePipelineConfig(kinecal::fuzz::Text(data, size), "pipeline.yaml", "conf");
  });
}
