#pragma once
// Real-time setup of the calling thread: memory locked (mlockall) and the SCHED_FIFO
// policy, each when the system permits it. What fails is reported once, not fatal.

#include <cstddef>
#include <string>

namespace pneumarm::io {

// what EnterRealtime obtained
struct RealtimeStatus {
  bool memory_locked = false;  // mlockall(MCL_CURRENT | MCL_FUTURE) succeeded
  bool sched_fifo = false;     // the thread runs SCHED_FIFO at `priority`
  int priority = 0;
  std::string warning;  // why either failed; empty if both succeeded
};

// stack prefaulted once memory is locked [bytes]
inline constexpr std::size_t kPrefaultStackBytes = 256 * 1024;

// locks memory, prefaults kPrefaultStackBytes of stack and asks for SCHED_FIFO at
// `priority` (1..99) for the calling thread
RealtimeStatus EnterRealtime(int priority);

// back to SCHED_OTHER and unlocked memory (after the loop)
void LeaveRealtime(const RealtimeStatus& status);

}  // namespace pneumarm::io
