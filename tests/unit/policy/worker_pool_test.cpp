#include "dodge/policy/worker_pool.hpp"

#include <gtest/gtest.h>

#include <stdexcept>
#include <vector>

namespace dodge::policy {
namespace {

// Every task index runs exactly once per run, run after run, for task counts below, at and
// above the thread count.
TEST(WorkerPool, RunsEveryTaskOncePerRun) {
  for (const int threads : {1, 2, 4}) {
    WorkerPool pool(threads);
    EXPECT_EQ(pool.threads(), threads);
    for (const int n : {0, 1, 3, 4, 17, 200}) {
      std::vector<int> hits(static_cast<std::size_t>(n), 0);
      for (int rep = 0; rep < 50; ++rep) {
        auto task = [&](int i) { ++hits[static_cast<std::size_t>(i)]; };
        pool.run(n, task);
      }
      for (int i = 0; i < n; ++i) EXPECT_EQ(hits[static_cast<std::size_t>(i)], 50) << threads << " threads, " << n << " tasks, task " << i;
    }
  }
}

TEST(WorkerPool, RefusesFewerThanOneThread) { EXPECT_THROW(WorkerPool(0), std::invalid_argument); }

// The scope sets the pool the layers of this thread see and restores the previous one.
TEST(PoolScope, NestsAndRestores) {
  WorkerPool a(1);
  WorkerPool b(2);
  EXPECT_EQ(PoolScope::current(), nullptr);
  {
    const PoolScope outer(&a);
    EXPECT_EQ(PoolScope::current(), &a);
    {
      const PoolScope inner(&b);
      EXPECT_EQ(PoolScope::current(), &b);
    }
    EXPECT_EQ(PoolScope::current(), &a);
  }
  EXPECT_EQ(PoolScope::current(), nullptr);
}

}  // namespace
}  // namespace dodge::policy
