#include "kinecal/pose_clustering.h"

#include <algorithm>

namespace kinecal {
namespace {

using Vector12d = Eigen::Matrix<double, 2 * kLogJoints, 1>;

// A subset being built: the sum of its samples' 12-vectors (theta1, theta2), relative to `origin`
// (its first sample) so that long sums lose no precision.
struct Accumulator {
  Vector12d origin = Vector12d::Zero();
  Vector12d sum = Vector12d::Zero();
  int samples = 0;
  int visits = 1;
  double t_first = 0.0;
  std::size_t begin = 0, end = 0;  // a piece's samples: [begin, end) of the merged log

  Vector12d Mean() const { return origin + sum / static_cast<double>(samples); }
  void Add(const Vector12d& q) {
    sum += q - origin;
    ++samples;
  }
  void Absorb(const Accumulator& other) {
    sum += other.sum + static_cast<double>(other.samples) * (other.origin - origin);
    samples += other.samples;
    visits += other.visits;
    t_first = std::min(t_first, other.t_first);
  }
};

Vector12d Stack(const MergedLog& log, std::size_t i) {
  Vector12d q;
  q << log.q1[i], log.q2[i];
  return q;
}

}  // namespace

ClusterResult ClusterPoses(const MergedLog& log, const std::vector<Dwell>& dwells,
                           const ClusterOptions& options) {
  // 1. Within each dwell, a new subset starts whenever a sample leaves the current one's radius.
  std::vector<Accumulator> pieces;
  for (const Dwell& dwell : dwells) {
    for (std::size_t i = dwell.begin; i < dwell.end; ++i) {
      const Vector12d q = Stack(log, i);
      if (i == dwell.begin || (q - pieces.back().Mean()).norm() > options.radius_rad) {
        Accumulator piece;
        piece.origin = q;
        piece.t_first = log.t[i];
        piece.begin = i;
        pieces.push_back(piece);
      }
      pieces.back().Add(q);
      pieces.back().end = i + 1;
    }
  }
  // 2. Returns to an earlier pose: merge each piece into the nearest earlier subset within the
  // radius, if any.
  std::vector<Accumulator> subsets;
  std::vector<int> subset_of_piece;
  subset_of_piece.reserve(pieces.size());
  for (const Accumulator& piece : pieces) {
    int nearest = -1;
    double nearest_distance = options.radius_rad;
    if (options.merge_returns) {
      const Vector12d mean = piece.Mean();
      for (std::size_t s = 0; s < subsets.size(); ++s) {
        const double d = (subsets[s].Mean() - mean).norm();
        if (d <= nearest_distance) {
          nearest = static_cast<int>(s);
          nearest_distance = d;
        }
      }
    }
    if (nearest < 0) {
      subset_of_piece.push_back(static_cast<int>(subsets.size()));
      subsets.push_back(piece);
    } else {
      subset_of_piece.push_back(nearest);
      subsets[nearest].Absorb(piece);
    }
  }
  // 3. Drop small subsets and average the rest.
  ClusterResult result;
  result.found = static_cast<int>(subsets.size());
  std::vector<int> kept_index(subsets.size(), -1);
  for (std::size_t k = 0; k < subsets.size(); ++k) {
    const Accumulator& s = subsets[k];
    if (s.samples < options.min_samples) {
      ++result.dropped_small;
      continue;
    }
    kept_index[k] = static_cast<int>(result.subsets.size());
    PoseSubset pose;
    const Vector12d mean = s.Mean();
    pose.q1 = mean.head<kLogJoints>();
    pose.q2 = mean.tail<kLogJoints>();
    pose.samples = s.samples;
    pose.visits = s.visits;
    pose.t_first = s.t_first;
    result.subsets.push_back(pose);
  }
  // 4. Which kept subset every sample went into.
  result.sample_subset.assign(log.size(), -1);
  for (std::size_t p = 0; p < pieces.size(); ++p) {
    const int subset = kept_index[subset_of_piece[p]];
    for (std::size_t i = pieces[p].begin; i < pieces[p].end; ++i) result.sample_subset[i] = subset;
  }
  return result;
}

}  // namespace kinecal
