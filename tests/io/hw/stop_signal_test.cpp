// SIGINT and SIGTERM as a polled flag while a StopSignalScope lives: the signal sets
// the flag instead of ending the process, a new scope clears it, and the previous
// handlers come back when the scope ends.

#include "pneumarm/io/hw/stop_signal.hpp"

#include <gtest/gtest.h>

#include <csignal>

namespace pneumarm::io {
namespace {

volatile std::sig_atomic_t g_previous_handler_calls = 0;
extern "C" void PreviousHandler(int) { g_previous_handler_calls = g_previous_handler_calls + 1; }

// the handler currently installed for `signal_number`
void (*CurrentHandler(int signal_number))(int) {
  struct sigaction now {};
  sigaction(signal_number, nullptr, &now);
  return now.sa_handler;
}

TEST(StopSignalScope, ASignalSetsTheFlagInsteadOfEndingTheProcess) {
  const StopSignalScope scope;
  EXPECT_EQ(StopSignalScope::received(), 0);
  // raise() runs the handler before it returns, on this thread
  ASSERT_EQ(std::raise(SIGTERM), 0);
  EXPECT_EQ(StopSignalScope::received(), SIGTERM);
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(StopSignalScope::received(), SIGINT);  // the latest signal
}

TEST(StopSignalScope, ANewScopeClearsTheFlag) {
  {
    const StopSignalScope scope;
    ASSERT_EQ(std::raise(SIGINT), 0);
    EXPECT_EQ(StopSignalScope::received(), SIGINT);
  }
  const StopSignalScope again;
  EXPECT_EQ(StopSignalScope::received(), 0);
}

TEST(StopSignalScope, ThePreviousHandlersAreRestored) {
  struct sigaction mine {};
  mine.sa_handler = PreviousHandler;
  sigemptyset(&mine.sa_mask);
  struct sigaction old_int {
  }, old_term{};
  sigaction(SIGINT, &mine, &old_int);
  sigaction(SIGTERM, &mine, &old_term);
  {
    const StopSignalScope scope;
    EXPECT_NE(CurrentHandler(SIGINT), &PreviousHandler);
    EXPECT_NE(CurrentHandler(SIGTERM), &PreviousHandler);
    ASSERT_EQ(std::raise(SIGTERM), 0);
    EXPECT_EQ(g_previous_handler_calls, 0);  // the scope's handler took it
  }
  EXPECT_EQ(CurrentHandler(SIGINT), &PreviousHandler);
  EXPECT_EQ(CurrentHandler(SIGTERM), &PreviousHandler);
  ASSERT_EQ(std::raise(SIGINT), 0);
  EXPECT_EQ(g_previous_handler_calls, 1);
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
}

}  // namespace
}  // namespace pneumarm::io
