#pragma once
// Chooses, call by call, between one thread and all of them by what each has
// cost lately. OpenMP's threads wait for each other at every parallel loop;
// on a busy computer (a robot's: camera drivers, planners, other nodes) the
// OS deschedules one of them and the others wait a time slice, so all threads
// can be many times slower than one (measured: a tracked frame 96 ms on two
// threads beside four CPU-bound processes on two cores, 8.9 ms on one). Idle,
// two threads are faster (3.0 against 5.1 ms). The team size never changes a
// result (ParallelFor's slots are summed in a fixed order), only the time.
#include <omp.h>

#include <algorithm>

namespace hippo {

class AdaptiveTeam {
 public:
  // fixed > 0: always that many threads; 0: choose.
  explicit AdaptiveTeam(int fixed = 0) : fixed_(fixed) {}

  // The team size for the next call: the cheaper one lately, and now and
  // then the other, so that a change of load is noticed: after 16 calls, and
  // after twice as many each time the other stays dearer (up to 256), since
  // each try of the dearer setting is a slow call (a latency spike under load).
  int Next() {
    const int all = omp_get_max_threads();
    if (fixed_ > 0) return fixed_;
    if (all <= 1) return 1;
    const int k = ms_[1] < 0 ? 1 : ms_[0] < 0 ? 0 : ms_[1] <= ms_[0] ? 1 : 0;
    exploring_ = ms_[0] >= 0 && ms_[1] >= 0 && ++since_ >= interval_;
    if (exploring_) since_ = 0;
    return (exploring_ ? 1 - k : k) == 1 ? all : 1;
  }

  // What the call that used `team` cost [ms].
  void Report(int team, double ms) {
    if (fixed_ > 0) return;
    const int k = team == 1 ? 0 : 1;
    if (exploring_) {
      // The explored setting takes its new cost outright (the old one is
      // stale); it wins (and is used from the next call on) or waits longer.
      ms_[k] = ms;
      interval_ = ms < ms_[1 - k] ? kFirstInterval : std::min(2 * interval_, kMaxInterval);
      return;
    }
    // The setting in use follows a decaying mean (one slow call is no trend).
    ms_[k] = ms_[k] < 0 ? ms : (1 - kRate) * ms_[k] + kRate * ms;
  }

 private:
  static constexpr int kFirstInterval = 16, kMaxInterval = 256;
  static constexpr double kRate = 0.3;
  int fixed_;
  double ms_[2] = {-1, -1};  // one thread, all threads [ms]; -1: not measured yet
  int since_ = 0, interval_ = kFirstInterval;
  bool exploring_ = false;
};

}  // namespace hippo
