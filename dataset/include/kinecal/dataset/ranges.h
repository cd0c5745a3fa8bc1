// The `dataset:` section of a scenario: the ranges from which `kinecal dataset` draws each
// episode's parameters, and the pictures it takes with --images.
//
//   dataset:
//     ranges:                                     # dotted scenario keys, as `montecarlo --set`
//       robots.1.base.translation_m: {uniform: [[1.35, -0.05, 0], [1.45, 0.05, 0]]}
//       robots.*.sampling.latency_s: {uniform: [0.002, 0.012]}
//       operator.calibration: {choice: [20, 37]}
//     images: {cameras: [front], size: [160, 120], labels: [depth, segmentation, keypoints]}
//
// uniform: [lo, hi] draws a number in [lo, hi); [[lo...], [hi...]] draws each component of a
// list. choice: [a, b, ...] picks one of the values (any YAML) with equal probability.
#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include "kinecal/base/overrides.h"
#include "kinecal/sim/scenario.h"

namespace kinecal::dataset {

struct Range {
  std::string key;                    ///< dotted scenario key ('*' allowed)
  enum class Kind { kUniform, kChoice } kind = Kind::kUniform;
  bool vector = false;                ///< uniform over lists ([[lo...], [hi...]])
  std::vector<double> lo, hi;         ///< uniform bounds (one entry for a scalar)
  std::vector<std::string> choices;   ///< choice: each value as YAML text
  int line = 0;                       ///< of the key in the scenario file
};

/// Largest picture with labels (dataset.images.labels): an episode keeps its pictures in
/// memory until its part is written, 640 x 480 x (3 + 4 + 2) bytes = 2.8 MB per picture and camera.
inline constexpr int kMaxLabelledWidth = 640;
inline constexpr int kMaxLabelledHeight = 480;

struct ImageSpec {
  std::vector<std::string> cameras{"default"};  ///< names from the scenario's `cameras:`
  int width = 160, height = 120;                ///< pixels
  /// dataset.images.labels: what is written beside each colour picture (docs/dataset.md).
  bool depth = false;         ///< `depth`: camera z per pixel [m], float32
  bool segmentation = false;  ///< `segmentation`: part per pixel, uint16, with the names table
  bool keypoints = false;     ///< `keypoints`: joints and flanges projected, the bases in the
                              ///< camera, the joint values true and logged
  bool AnyLabel() const { return depth || segmentation || keypoints; }
};

struct DatasetSpec {
  std::vector<Range> ranges;  ///< sorted by key: the order in which they are drawn
  ImageSpec images;
  bool has_section = false;   ///< whether the scenario has a dataset: section
};

/// Reads the `dataset:` section of scenario.text (an empty spec without one). Every range is
/// checked by applying each bound (each choice) to the scenario and parsing it again, so a key
/// the scenario format does not know, or a value it does not accept, fails here. Throws InputError(scenario.source, line,
/// "dataset.ranges.<key>" or "dataset.images...", what) for an unknown entry or distribution,
/// a non-numeric bound, lo > hi, lists of different lengths, an empty choice, a key that does not
/// exist or may not be drawn (seed, dataset.*).
DatasetSpec ParseDatasetSpec(const sim::Scenario& scenario);

/// The seed of episode `episode`: base::TrialSeed(scenario_seed, 0, episode), the rule of
/// kinecal montecarlo's trials.
std::uint64_t EpisodeSeed(std::uint64_t scenario_seed, std::uint64_t episode);

/// One value per range, in spec order, drawn from sim::Rng(episode_seed, "dataset/ranges"); the
/// values are YAML text (numbers printed with 17 significant digits, so they parse back exactly).
std::vector<base::Override> DrawParameters(const DatasetSpec& spec, std::uint64_t episode_seed);

/// The scenario of one episode: the drawn parameters applied to scenario.text, `seed` set to the
/// episode seed (so the DH deviations, the operator's targets and the sensor noise are drawn from
/// it too), parsed again with the scenario's file name and directory.
sim::Scenario EpisodeScenario(const sim::Scenario& scenario,
                              const std::vector<base::Override>& parameters,
                              std::uint64_t episode_seed);

}  // namespace kinecal::dataset
