#pragma once
// Why a deployment run ended, and the exit code of `pneumarm deploy` for each reason
// (docs/io.md). Every reason other than kCompleted leaves the valve at 0 V.

namespace pneumarm::io {

enum class SafeStopReason {
  kCompleted,          // the duration elapsed                              exit 0
  kBadInput,           // URL, map version, configuration                   exit 2
  kCommandOutOfRange,  // the controller asked for NaN or beyond the valve  exit 2
  kSignal,             // SIGINT or SIGTERM                                 exit 3
  kConnectionLost,     // the link to the unit closed or failed             exit 4
  kTimeout,            // a read or write got no reply in time              exit 5
  kStaleData,          // the unit's heartbeat stopped changing             exit 6
  kOverruns,           // too many missed deadlines in a row                exit 7
  kSoftLimit,          // the piston left its soft limits                   exit 8
  kInvalidData,        // a NaN or invalid field in the measurement         exit 9
  kDeviceFault,        // the unit reports a fault (e.g. its watchdog)      exit 10
};

// snake_case name of a reason ("stale_data"), as written to rt.json
const char* SafeStopName(SafeStopReason reason) noexcept;
// the process exit code for a reason
int SafeStopExitCode(SafeStopReason reason) noexcept;

}  // namespace pneumarm::io
