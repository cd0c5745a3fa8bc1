// Heap accounting for memory-growth tests and benchmarks: heap_counter.cc replaces the global
// operator new / delete with counting versions (on malloc), so a program linked with
// kinecal_heap_counter sees every byte held through new, std::vector and std::string.
// Eigen's dynamic matrices allocate with malloc directly and are not counted.
#pragma once

#include <cstddef>

namespace kinecal::testing {

/// Bytes currently held through operator new.
std::size_t HeapBytesInUse();
/// The largest HeapBytesInUse() since the last ResetHeapPeak().
std::size_t HeapPeakBytes();
/// Starts a new peak from the bytes in use now.
void ResetHeapPeak();

}  // namespace kinecal::testing
