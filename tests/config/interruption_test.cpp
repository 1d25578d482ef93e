// SIGINT and SIGTERM as a request to stop while an InterruptionScope lives: the
// signal is recorded instead of ending the process, ThrowIfInterrupted turns it into
// Interrupted with the exit code 128 + the signal, nested scopes share the record and
// the outermost restores the handlers.

#include "pneumarm/config/interruption.hpp"

#include <gtest/gtest.h>

#include <csignal>
#include <thread>

namespace pneumarm::config {
namespace {

int g_previous_calls = 0;
extern "C" void Previous(int) { ++g_previous_calls; }

TEST(InterruptionScope, ASignalIsRecordedAndThrownAsInterrupted) {
  const InterruptionScope scope;
  EXPECT_EQ(ReceivedStopSignal(), 0);
  EXPECT_NO_THROW(ThrowIfInterrupted());
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(ReceivedStopSignal(), SIGINT);
  try {
    ThrowIfInterrupted();
    FAIL() << "a received SIGINT must throw";
  } catch (const Interrupted& e) {
    EXPECT_EQ(e.signal_number(), SIGINT);
    EXPECT_EQ(e.exit_code(), 130);
    EXPECT_STREQ(e.what(), "stopped by SIGINT");
  }
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_EQ(Interrupted(ReceivedStopSignal()).exit_code(), 143);
}

TEST(InterruptionScope, ThreadsSeeTheSignal) {
  const InterruptionScope scope;
  ASSERT_EQ(std::raise(SIGTERM), 0);
  int seen = 0;
  std::thread worker([&seen] { seen = ReceivedStopSignal(); });
  worker.join();
  EXPECT_EQ(seen, SIGTERM);
}

TEST(InterruptionScope, AnInnerScopeKeepsASignalReceivedBeforeIt) {
  const InterruptionScope outer;
  ASSERT_EQ(std::raise(SIGTERM), 0);
  {
    const InterruptionScope inner;  // e.g. the real-time loop's, inside deploy's
    EXPECT_EQ(ReceivedStopSignal(), SIGTERM);
  }
  // the inner scope's end leaves the handlers installed
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(ReceivedStopSignal(), SIGINT);
}

TEST(InterruptionScope, TheOutermostScopeClearsTheRecordAndRestoresTheHandlers) {
  struct sigaction mine {};
  mine.sa_handler = Previous;
  sigemptyset(&mine.sa_mask);
  struct sigaction old_int {}, old_term{};
  sigaction(SIGINT, &mine, &old_int);
  sigaction(SIGTERM, &mine, &old_term);
  {
    const InterruptionScope scope;
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_EQ(g_previous_calls, 0);
  }
  EXPECT_EQ(ReceivedStopSignal(), 0);  // the signal belonged to the ended scope
  {
    const InterruptionScope again;
    EXPECT_EQ(ReceivedStopSignal(), 0);
  }
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_EQ(g_previous_calls, 1);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace
}  // namespace pneumarm::config
