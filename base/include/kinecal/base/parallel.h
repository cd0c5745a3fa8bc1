// The worker pool of kinecal montecarlo and kinecal dataset: `jobs` threads take the items
// 0 .. n-1 in increasing order, one at a time, until all are taken or one asks to stop. Which
// thread runs an item, and when, is not deterministic; callers make results independent of it
// (per-item seeds, per-item outputs).
#pragma once

#include <cstddef>
#include <functional>

namespace kinecal::base {

/// Runs item(k) for k = 0 .. n-1 on min(jobs, n) threads (at least 1) and waits for them. An item
/// that returns false stops the pool: items not yet started are not run. An exception thrown by
/// an item also stops the pool and is rethrown (the first one) after every thread has finished.
void ParallelFor(std::size_t n, int jobs, const std::function<bool(std::size_t)>& item);

}  // namespace kinecal::base
