#include "heap_counter.h"

#include <malloc.h>

#include <atomic>
#include <cstdlib>
#include <new>

namespace kinecal::testing {
namespace {

std::atomic<std::size_t> in_use{0};
std::atomic<std::size_t> peak{0};

void* Counted(void* p) {
  if (!p) throw std::bad_alloc();
  const std::size_t now = in_use.fetch_add(malloc_usable_size(p)) + malloc_usable_size(p);
  std::size_t seen = peak.load();
  while (now > seen && !peak.compare_exchange_weak(seen, now)) {
  }
  return p;
}

void Release(void* p) noexcept {
  if (!p) return;
  in_use.fetch_sub(malloc_usable_size(p));
  std::free(p);
}

// aligned_alloc needs a size that is a multiple of the alignment.
void* AlignedAlloc(std::size_t size, std::align_val_t align) {
  const auto a = static_cast<std::size_t>(align);
  return std::aligned_alloc(a, (size + a - 1) / a * a);
}

}  // namespace

std::size_t HeapBytesInUse() { return in_use.load(); }
std::size_t HeapPeakBytes() { return peak.load(); }
void ResetHeapPeak() { peak.store(in_use.load()); }

}  // namespace kinecal::testing

using kinecal::testing::AlignedAlloc;
using kinecal::testing::Counted;
using kinecal::testing::Release;

void* operator new(std::size_t size) { return Counted(std::malloc(size ? size : 1)); }
void* operator new[](std::size_t size) { return Counted(std::malloc(size ? size : 1)); }
void* operator new(std::size_t size, std::align_val_t align) {
  return Counted(AlignedAlloc(size ? size : 1, align));
}
void* operator new[](std::size_t size, std::align_val_t align) {
  return Counted(AlignedAlloc(size ? size : 1, align));
}
void operator delete(void* p) noexcept { Release(p); }
void operator delete[](void* p) noexcept { Release(p); }
void operator delete(void* p, std::size_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t) noexcept { Release(p); }
void operator delete(void* p, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::align_val_t) noexcept { Release(p); }
void operator delete(void* p, std::size_t, std::align_val_t) noexcept { Release(p); }
void operator delete[](void* p, std::size_t, std::align_val_t) noexcept { Release(p); }
