#pragma once
// A parallel loop over [0, n) on OpenMP's threads (the pool Open3D's own
// calls use). An exception thrown by `body` must not cross the OpenMP region
// (that terminates the program): the first one is kept and rethrown after
// the loop. Results are deterministic when `body(i)` writes only slot i.
#include <exception>
#include <mutex>

namespace hippo {

template <typename Body>
void ParallelFor(int n, Body&& body) {
  std::exception_ptr error;
  std::mutex error_mutex;
#pragma omp parallel for schedule(dynamic, 1)
  for (int i = 0; i < n; ++i) {
    try {
      body(i);
    } catch (...) {
      std::lock_guard<std::mutex> lock(error_mutex);
      if (!error) error = std::current_exception();
    }
  }
  if (error) std::rethrow_exception(error);
}

}  // namespace hippo
