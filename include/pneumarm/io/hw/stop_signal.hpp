#pragma once
// SIGINT and SIGTERM turned into a flag that loops poll once per period: while a
// StopSignalScope lives, the signals set the flag instead of killing the process.

#include <csignal>

namespace pneumarm::io {

class StopSignalScope {
 public:
  // installs the handlers and clears the flag
  StopSignalScope();
  // restores the previous handlers
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

  // the signal number received since construction, or 0
  static int received() noexcept;

 private:
  struct sigaction old_int_ {};
  struct sigaction old_term_ {};
};

}  // namespace pneumarm::io
