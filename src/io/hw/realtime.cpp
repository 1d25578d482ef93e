#include "pneumarm/io/hw/realtime.hpp"

#include <pthread.h>
#include <sched.h>
#include <sys/mman.h>

#include <cerrno>
#include <cstring>

namespace pneumarm::io {
namespace {

// where PrefaultStack leaves a byte, so that its writes cannot be optimised away
volatile unsigned char g_prefault_sink = 0;

// touches the stack so that its pages are resident before the loop
void PrefaultStack() {
  volatile unsigned char stack[kPrefaultStackBytes];
  for (std::size_t i = 0; i < kPrefaultStackBytes; i += 4096) stack[i] = 1;
  g_prefault_sink = stack[kPrefaultStackBytes / 2];
}

}  // namespace

RealtimeStatus EnterRealtime(int priority) {
  RealtimeStatus status;
  status.priority = priority;
  if (mlockall(MCL_CURRENT | MCL_FUTURE) == 0) {
    status.memory_locked = true;
    PrefaultStack();
  } else {
    status.warning = std::string("mlockall: ") + std::strerror(errno);
  }
  sched_param param{};
  param.sched_priority = priority;
  const int rc = pthread_setschedparam(pthread_self(), SCHED_FIFO, &param);
  if (rc == 0) {
    status.sched_fifo = true;
  } else {
    if (!status.warning.empty()) status.warning += "; ";
    status.warning += std::string("SCHED_FIFO: ") + std::strerror(rc);
  }
  return status;
}

void LeaveRealtime(const RealtimeStatus& status) {
  if (status.sched_fifo) {
    sched_param param{};
    pthread_setschedparam(pthread_self(), SCHED_OTHER, &param);
  }
  if (status.memory_locked) munlockall();
}

}  // namespace pneumarm::io
