#include "kinecal/base/parallel.h"

#include <algorithm>
#include <atomic>
#include <exception>
#include <mutex>
#include <thread>
#include <vector>

namespace kinecal::base {

void ParallelFor(std::size_t n, int jobs, const std::function<bool(std::size_t)>& item) {
  std::atomic<std::size_t> next{0};
  std::mutex mutex;  // guards error
  std::exception_ptr error;
  auto worker = [&]() {
    for (;;) {
      const std::size_t k = next.fetch_add(1);
      if (k >= n) return;
      bool go_on = false;
      try {
        go_on = item(k);
      } catch (...) {
        std::lock_guard<std::mutex> lock(mutex);
        if (!error) error = std::current_exception();
      }
      if (!go_on) {
        next = n;
        return;
      }
    }
  };
  const std::size_t threads_wanted = std::min<std::size_t>(static_cast<std::size_t>(std::max(1, jobs)), n);
  std::vector<std::thread> threads;
  for (std::size_t i = 0; i < threads_wanted; ++i) threads.emplace_back(worker);
  for (std::thread& t : threads) t.join();
  if (error) std::rethrow_exception(error);
}

}  // namespace kinecal::base
