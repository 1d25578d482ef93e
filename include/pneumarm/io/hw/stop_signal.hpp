#pragma once
// SIGINT and SIGTERM turned into a flag that loops poll once per period: while a
// StopSignalScope lives, the signals set the flag instead of killing the process. The
// flag and the handlers are config::InterruptionScope's, shared with the scope a
// command may hold around the whole of its work.

#include "pneumarm/config/interruption.hpp"

namespace pneumarm::io {

class StopSignalScope {
 public:
  // installs the handlers and clears the flag, unless a scope around it already did
  StopSignalScope();
  // restores the previous handlers, if it installed them
  ~StopSignalScope();
  StopSignalScope(const StopSignalScope&) = delete;
  StopSignalScope& operator=(const StopSignalScope&) = delete;

  // the signal number received since the outermost scope began, or 0
  static int received() noexcept;

 private:
  config::InterruptionScope scope_;
};

}  // namespace pneumarm::io
