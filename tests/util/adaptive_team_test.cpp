// AdaptiveTeam: the cheaper team size by reported cost, the other one now and
// then (ever more rarely while it stays dearer), and a switch back when the
// load goes away.
#include "hippo/util/adaptive_team.h"

#include <gtest/gtest.h>
#include <omp.h>

#include "hippo/util/parallel.h"

namespace hippo {
namespace {

// Runs `calls` calls whose cost is cost(team); returns how many used one thread.
template <typename Cost>
int CallsOnOneThread(AdaptiveTeam* team, int calls, Cost cost) {
  int one = 0;
  for (int i = 0; i < calls; ++i) {
    const int t = team->Next();
    one += t == 1;
    team->Report(t, cost(t));
  }
  return one;
}

TEST(AdaptiveTeam, TakesTheCheaperSettingAndNoticesALoadChange) {
  if (omp_get_max_threads() < 2) GTEST_SKIP() << "one OpenMP thread: nothing to choose";
  AdaptiveTeam team;
  // Busy machine: all threads 96 ms, one 9 ms. After the two first tries,
  // one thread but for tries of all after 16, 32, 64, 128, 256, 256... calls.
  const auto busy = [](int t) { return t == 1 ? 9.0 : 96.0; };
  const int one_busy = CallsOnOneThread(&team, 1000, busy);
  EXPECT_EQ(1000 - one_busy, 7);  // the first call, then tries after 16, 32, 64, 128, 256, 256
  // Idle again: all threads 3 ms, one 5 ms: the next try (within 256 calls)
  // switches, and from then on one thread is tried after 16, 32, ... calls.
  const auto idle = [](int t) { return t == 1 ? 5.0 : 3.0; };
  CallsOnOneThread(&team, 257, idle);
  const int one_idle = CallsOnOneThread(&team, 496, idle);
  EXPECT_LE(one_idle, 5);
  EXPECT_GT(one_idle, 0);  // it kept trying
}

TEST(AdaptiveTeam, FixedCountIsKeptAndScopesRestore) {
  AdaptiveTeam fixed(3);
  for (int i = 0; i < 40; ++i) {
    EXPECT_EQ(fixed.Next(), 3);
    fixed.Report(3, i);
  }
  EXPECT_EQ(ParallelTeamSize(), 0);
  {
    const TeamScope one(1);
    EXPECT_EQ(ParallelTeamSize(), 1);
    int inside = -1;
    ParallelFor(4, [&](int) { inside = omp_in_parallel(); });  // inline on this thread
    EXPECT_EQ(inside, 0);
  }
  EXPECT_EQ(ParallelTeamSize(), 0);
}

}  // namespace
}  // namespace hippo
