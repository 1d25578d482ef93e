// The real-time setup reports what it obtained, truthfully and whatever the privileges:
// the thread's policy is SCHED_FIFO exactly when it says so, the warning names what
// failed, and LeaveRealtime puts the thread back to SCHED_OTHER.

#include "pneumarm/io/hw/realtime.hpp"

#include <pthread.h>
#include <sched.h>

#include <gtest/gtest.h>

#include <string>
#include <thread>

namespace pneumarm::io {
namespace {

int CurrentPolicy() {
  int policy = -1;
  sched_param param{};
  pthread_getschedparam(pthread_self(), &policy, &param);
  return policy;
}

// runs `f` on a thread of its own, so the test's thread keeps its policy
template <typename F>
void OnOwnThread(F f) {
  std::thread t(f);
  t.join();
}

TEST(EnterRealtime, ReportsThePolicyTheThreadActuallyHas) {
  OnOwnThread([] {
    const RealtimeStatus status = EnterRealtime(10);
    EXPECT_EQ(status.priority, 10);
    EXPECT_EQ(CurrentPolicy() == SCHED_FIFO, status.sched_fifo);
    // the warning is empty exactly when both succeeded, and names what failed
    EXPECT_EQ(status.warning.empty(), status.memory_locked && status.sched_fifo) << status.warning;
    if (!status.sched_fifo) {
      EXPECT_NE(status.warning.find("SCHED_FIFO"), std::string::npos);
    }
    if (!status.memory_locked) {
      EXPECT_NE(status.warning.find("mlockall"), std::string::npos);
    }
    LeaveRealtime(status);
    EXPECT_EQ(CurrentPolicy(), SCHED_OTHER);
  });
}

TEST(EnterRealtime, AnInvalidPriorityIsReportedNotFatal) {
  // SCHED_FIFO priorities are 1..99: 0 is refused by the kernel for everyone
  OnOwnThread([] {
    const RealtimeStatus status = EnterRealtime(0);
    EXPECT_FALSE(status.sched_fifo);
    EXPECT_NE(status.warning.find("SCHED_FIFO"), std::string::npos) << status.warning;
    EXPECT_EQ(CurrentPolicy(), SCHED_OTHER);
    LeaveRealtime(status);
    EXPECT_EQ(CurrentPolicy(), SCHED_OTHER);
  });
}

}  // namespace
}  // namespace pneumarm::io
