// libFuzzer target: a study's trials.csv (`kinecal montecarlo` resuming, `kinecal merge`;
// study/src/trial_table.cc). The study's swept keys come from the input's own first line (the
// fields between `trial` and `seed`), so inputs can carry a header the reader accepts.
#include <algorithm>

#include "fuzz_target.h"
#include "kinecal/study/trial_table.h"
#include "kinecal/text.h"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  const std::string text = kinecal::fuzz::Text(data, size);
  const std::vector<std::string> first = kinecal::SplitQuotedCsvLine(text.substr(0, text.find('\n')));
  std::vector<std::string> keys;
  const auto seed = std::find(first.begin(), first.end(), "seed");
  if (first.size() > 2 && seed != first.end() && seed - first.begin() >= 2) {
    keys.assign(first.begin() + 2, seed);
  }
  return kinecal::fuzz::Run([&] {
    (void)kinecal::study::ParseTrialsCsv(text, "trials.csv", kinecal::study::CsvHeader(keys),
                                         keys.size());
  });
}
