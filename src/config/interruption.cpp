#include "pneumarm/config/interruption.hpp"

#include <atomic>
#include <csignal>
#include <cstring>
#include <string>

namespace pneumarm::config {
namespace {

// lock-free, so storing from the handler is async-signal-safe and reading it from any
// thread is well defined
std::atomic<int> g_received{0};
static_assert(std::atomic<int>::is_always_lock_free);

// scopes alive; they are made and ended on one thread (the command's)
std::atomic<int> g_depth{0};
struct sigaction g_old_int {};
struct sigaction g_old_term {};

extern "C" void OnStopSignal(int signal_number) {
  g_received.store(signal_number, std::memory_order_relaxed);
}

}  // namespace

InterruptionScope::InterruptionScope() {
  if (g_depth++ > 0) return;
  g_received.store(0);
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  // no SA_RESTART: a blocking wait (a sleep, a socket) returns EINTR and can poll
  sigaction(SIGINT, &action, &g_old_int);
  sigaction(SIGTERM, &action, &g_old_term);
}

InterruptionScope::~InterruptionScope() {
  if (--g_depth > 0) return;
  sigaction(SIGINT, &g_old_int, nullptr);
  sigaction(SIGTERM, &g_old_term, nullptr);
  g_received.store(0);
}

int ReceivedStopSignal() noexcept { return g_received.load(std::memory_order_relaxed); }

Interrupted::Interrupted(int signal_number)
    : std::runtime_error(std::string("stopped by ") +
                         (signal_number == SIGINT    ? "SIGINT"
                          : signal_number == SIGTERM ? "SIGTERM"
                                                     : "signal " + std::to_string(signal_number))),
      signal_number_(signal_number) {}

void ThrowIfInterrupted() {
  if (const int s = ReceivedStopSignal(); s != 0) throw Interrupted(s);
}

}  // namespace pneumarm::config
