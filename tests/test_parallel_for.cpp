// parallel_for on the process-wide worker pool: every index exactly once whatever the thread
// count (the pool grows and is reused), exceptions reach the caller and leave the pool usable,
// and calls from inside a body or from a second thread at the same time run serially.
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <stdexcept>
#include <thread>
#include <vector>

#include "framework/parallel_for.h"

using namespace lobatto;

namespace {

std::vector<int> hits(int n, int threads) {
  std::vector<std::atomic<int>> count(n);
  parallel_for(n, threads, [&](int i) { ++count[i]; });
  std::vector<int> out(n);
  for (int i = 0; i < n; ++i) out[i] = count[i];
  return out;
}

}  // namespace

TEST(ParallelFor, EveryIndexExactlyOnceForAnyThreadCount) {
  for (int round = 0; round < 50; ++round)
    for (int threads : {1, 2, 3, 8, 0})
      for (int n : {0, 1, 2, 7, 100})
        EXPECT_EQ(hits(n, threads), std::vector<int>(n, 1)) << threads << " " << n;
}

TEST(ParallelFor, UsesTheWorkersItWasGiven) {
  // Two items that wait (up to 10 s) for each other: both see the other only if two threads run
  // them at once; run one after the other, the first gives up.
  std::atomic<int> arrived{0}, met{0};
  parallel_for(2, 2, [&](int) {
    ++arrived;
    const auto give_up = std::chrono::steady_clock::now() + std::chrono::seconds(10);
    while (arrived < 2 && std::chrono::steady_clock::now() < give_up) std::this_thread::yield();
    if (arrived == 2) ++met;
  });
  EXPECT_EQ(met, 2);
}

TEST(ParallelFor, CallsAfterTheWorkersFellAsleepCountEveryIndexOnce) {
  // Between calls longer than a worker spins (200 µs): the caller may take every item before a
  // sleeping worker wakes, and that worker must then take none of this call's or the next's.
  for (int round = 0; round < 40; ++round) {
    std::this_thread::sleep_for(std::chrono::microseconds(round % 2 ? 1000 : 50));
    for (int n : {1, 2, 3, 50}) EXPECT_EQ(hits(n, 2), std::vector<int>(n, 1)) << round << " " << n;
  }
}

TEST(ParallelFor, AnExceptionReachesTheCallerAndThePoolStaysUsable) {
  EXPECT_THROW(parallel_for(100, 2,
                            [](int i) {
                              if (i == 37) throw std::runtime_error("item 37");
                            }),
               std::runtime_error);
  EXPECT_EQ(hits(64, 2), std::vector<int>(64, 1));
}

TEST(ParallelFor, NestedAndConcurrentCallsComplete) {
  std::vector<std::atomic<int>> count(20 * 30);
  parallel_for(20, 2, [&](int i) { parallel_for(30, 2, [&](int j) { ++count[i * 30 + j]; }); });
  for (auto& c : count) EXPECT_EQ(c, 1);
  std::vector<int> a, b;
  std::thread other([&] {
    for (int k = 0; k < 200; ++k) a = hits(50, 2);
  });
  for (int k = 0; k < 200; ++k) b = hits(50, 2);
  other.join();
  EXPECT_EQ(a, std::vector<int>(50, 1));
  EXPECT_EQ(b, std::vector<int>(50, 1));
}

TEST(ParallelFor, AForkedChildGetsAPoolOfItsOwn) {
  // The sweep and compare commands solve each point in a fork()ed child, which has none of the
  // parent's worker threads: with the parent's pool it would wait for them forever.
  EXPECT_EQ(hits(16, 2), std::vector<int>(16, 1));  // the parent's pool has a worker now
  const pid_t pid = fork();
  ASSERT_GE(pid, 0);
  if (pid == 0) {
    alarm(20);  // a hang ends the child with SIGALRM
    const bool ok = hits(1000, 2) == std::vector<int>(1000, 1) && hits(10, 3) == std::vector<int>(10, 1);
    _exit(ok ? 0 : 1);
  }
  int status = 0;
  ASSERT_EQ(waitpid(pid, &status, 0), pid);
  EXPECT_TRUE(WIFEXITED(status)) << "child ended by signal " << (WIFSIGNALED(status) ? WTERMSIG(status) : 0);
  EXPECT_EQ(WIFEXITED(status) ? WEXITSTATUS(status) : -1, 0);
}
