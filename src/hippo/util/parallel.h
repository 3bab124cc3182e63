#pragma once
// A parallel loop over [0, n) on OpenMP's threads (the pool Open3D's own
// calls use). An exception thrown by `body` must not cross the OpenMP region
// (that terminates the program): the first one is kept and rethrown after
// the loop. Results are deterministic when `body(i)` writes only slot i.
#include <cstdint>
#include <exception>
#include <mutex>

#include <omp.h>

namespace hippo {

// How many threads ParallelFor uses when called from this thread: 0 = all
// of OpenMP's (omp_get_max_threads()), 1 = inline on this thread. Results do
// not depend on it (each body writes its own slot); only the time does.
inline int& ParallelTeamSize() {
  thread_local int team = 0;
  return team;
}

// Sets this thread's team size for a scope (AdaptiveTeam picks it per frame).
class TeamScope {
 public:
  explicit TeamScope(int team) : saved_(ParallelTeamSize()) { ParallelTeamSize() = team; }
  ~TeamScope() { ParallelTeamSize() = saved_; }
  TeamScope(const TeamScope&) = delete;
  TeamScope& operator=(const TeamScope&) = delete;

 private:
  int saved_;
};

template <typename Body>
void ParallelFor(int n, Body&& body) {
  const int team = ParallelTeamSize();
  if (n <= 1 || team == 1 || omp_in_parallel()) {
    // Nested (e.g. a crop loop inside register's loop over hypotheses): the
    // outer loop already has every thread, a team of one would be overhead.
    for (int i = 0; i < n; ++i) body(i);
    return;
  }
  std::exception_ptr error;
  std::mutex error_mutex;
#pragma omp parallel for schedule(dynamic, 1) num_threads(team > 0 ? team : omp_get_max_threads())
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

// [0, n) cut into `blocks` contiguous ranges, body(block, begin, end) run
// in parallel. The cut depends on n and blocks only, not on the thread
// count: a reduction that keeps one partial per block and sums the partials
// in block order gives the same bits on any number of threads.
template <typename Body>
void ParallelBlocks(int n, int blocks, Body&& body) {
  ParallelFor(blocks, [&](int b) {
    body(b, int(int64_t(n) * b / blocks), int(int64_t(n) * (b + 1) / blocks));
  });
}

// Open3D calls inside this scope run on the calling thread alone. Open3D
// 0.16's ICP adds per-thread partial sums and appends per-thread
// correspondence lists in the order the threads finish, and its RANSAC plane
// fit stops on whichever thread first meets the target, so two runs on the
// same input can differ; ICP then amplifies last-bit differences to tenths of
// a millimetre (seen: the first pose of a pipeline run, 0.56 mm apart in two
// runs under load). Where a result must be reproducible and the call is small
// (the dreamer's scale ICP, the support plane) one thread is cheap. Only this
// thread's setting changes: the tracker's thread keeps its team.
class SerialOpenMpScope {
 public:
  SerialOpenMpScope() : saved_(omp_get_max_threads()) { omp_set_num_threads(1); }
  ~SerialOpenMpScope() { omp_set_num_threads(saved_); }
  SerialOpenMpScope(const SerialOpenMpScope&) = delete;
  SerialOpenMpScope& operator=(const SerialOpenMpScope&) = delete;

 private:
  int saved_;
};

// Row blocks of the refiner's crop loops: enough for two to eight cores to
// balance, few enough that a block is much more than the fork/join cost.
constexpr int kCropBlocks = 8;

}  // namespace hippo
