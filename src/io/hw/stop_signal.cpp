#include "pneumarm/io/hw/stop_signal.hpp"

namespace pneumarm::io {
namespace {

volatile std::sig_atomic_t g_received = 0;

extern "C" void OnStopSignal(int signal_number) { g_received = signal_number; }

}  // namespace

StopSignalScope::StopSignalScope() {
  g_received = 0;
  struct sigaction action {};
  action.sa_handler = OnStopSignal;
  sigemptyset(&action.sa_mask);
  sigaction(SIGINT, &action, &old_int_);
  sigaction(SIGTERM, &action, &old_term_);
}

StopSignalScope::~StopSignalScope() {
  sigaction(SIGINT, &old_int_, nullptr);
  sigaction(SIGTERM, &old_term_, nullptr);
}

int StopSignalScope::received() noexcept { return g_received; }

}  // namespace pneumarm::io
