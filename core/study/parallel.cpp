#include "study/parallel.h"

#include <algorithm>
#include <mutex>
#include <thread>
#include <vector>

namespace needlelab {

int jobCount(int jobs) {
  return jobs > 0 ? jobs : std::max(1, static_cast<int>(std::thread::hardware_concurrency()));
}

std::string parallelFor(int n, int jobs, const std::function<void(int)>& fn,
                        const std::atomic<bool>* cancel, const std::function<void()>& after_each) {
  std::atomic<int> next{0};
  std::atomic<bool> failed{false};
  std::mutex error_mutex;
  std::string first_error;
  auto work = [&] {
    for (int i = next++; i < n; i = next++) {
      if ((cancel && cancel->load()) || failed.load()) return;
      try {
        fn(i);
      } catch (const std::exception& e) {
        std::lock_guard lock(error_mutex);
        if (first_error.empty()) first_error = e.what();
        failed = true;
        return;
      }
      if (after_each) after_each();
    }
  };
  std::vector<std::thread> pool;
  for (int j = 1; j < std::min(jobCount(jobs), n); ++j) pool.emplace_back(work);
  work();
  for (std::thread& t : pool) t.join();
  return first_error;
}

}  // namespace needlelab
