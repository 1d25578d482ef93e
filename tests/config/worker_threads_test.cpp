#include "pneumarm/config/worker_threads.hpp"

#include <gtest/gtest.h>

#include <thread>

namespace pneumarm::config {
namespace {

TEST(WorkerThreads, AskedForIsGivenNoneOrLessIsOnePerCore) {
  EXPECT_EQ(WorkerThreads(1), 1);
  EXPECT_EQ(WorkerThreads(7), 7);
  const unsigned cores = std::thread::hardware_concurrency();
  const int per_core = cores == 0 ? 1 : static_cast<int>(cores);
  EXPECT_EQ(WorkerThreads(0), per_core);
  EXPECT_EQ(WorkerThreads(-3), per_core);
}

}  // namespace
}  // namespace pneumarm::config
