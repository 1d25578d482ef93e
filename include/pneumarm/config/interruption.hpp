#pragma once
// SIGINT and SIGTERM as a request to stop. While an InterruptionScope lives, the
// signals only record their number (an async-signal-safe lock-free atomic store); the
// work loops poll the record (ThrowIfInterrupted: the simulation's control periods,
// the reproduction's worker threads, the rendered frames, the wait for gnuplot) and
// unwind with Interrupted, so that the staging objects (AtomicFile, StagingDir,
// VideoEncoder) remove their temporary outputs on the way out and the program exits
// with 128 + the signal's number (130, 143). Loops with a safe stop of their own (the
// real-time loop, the emulated unit) read the record through io::StopSignalScope.

#include <stdexcept>

namespace pneumarm::config {

class InterruptionScope {
 public:
  // the outermost scope installs the handlers and clears the record; scopes inside it
  // share both (a signal that came before an inner scope began still counts)
  InterruptionScope();
  // the outermost scope restores the handlers it found and clears the record
  ~InterruptionScope();
  InterruptionScope(const InterruptionScope&) = delete;
  InterruptionScope& operator=(const InterruptionScope&) = delete;
};

// the number of the latest stop signal received while the scopes live, or 0 (also
// once the outermost has ended)
int ReceivedStopSignal() noexcept;

// the work stopped by a stop signal
class Interrupted : public std::runtime_error {
 public:
  explicit Interrupted(int signal_number);
  int signal_number() const noexcept { return signal_number_; }
  // the process's exit code for it: 128 + the signal's number (SIGINT 130, SIGTERM 143)
  int exit_code() const noexcept { return 128 + signal_number_; }

 private:
  int signal_number_;
};

// throws Interrupted if a stop signal was received
void ThrowIfInterrupted();

}  // namespace pneumarm::config
