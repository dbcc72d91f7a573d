#pragma once

#include <atomic>
#include <functional>
#include <string>

namespace needlelab {

/// The worker threads to use: `jobs` if positive, otherwise one per core.
[[nodiscard]] int jobCount(int jobs);

/// Runs fn(i) for every i in [0, n) on `jobs` threads (the caller's among them), each index
/// once. Every result goes to its own slot, so the outcome does not depend on the number of
/// jobs. Stops taking new indices once `cancel` is set or an fn throws; returns the first
/// exception's message (empty if none). `after_each` runs after every finished index.
[[nodiscard]] std::string parallelFor(int n, int jobs, const std::function<void(int)>& fn,
                                      const std::atomic<bool>* cancel = nullptr,
                                      const std::function<void()>& after_each = {});

}  // namespace needlelab
