#pragma once
// The one control loop, for `run` (a simulated plant, unpaced) and `deploy` (any plant,
// paced): every period, at an absolute deadline when paced (clock_nanosleep on
// CLOCK_MONOTONIC, TIMER_ABSTIME): read the plant, check it, run the ControlCycle,
// write the command, log the row. Memory is locked and SCHED_FIFO requested when
// permitted (a warning otherwise); the log and the jitter buffer are allocated before
// the first period, nothing is allocated, thrown or printed inside it. Any fault, a
// stop signal or a streak of overruns ends the loop in the safe state (Deactivate).

#include <functional>
#include <string>
#include <vector>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/io/hw/plant.hpp"
#include "pneumarm/io/hw/realtime.hpp"
#include "pneumarm/io/hw/rt_stats.hpp"
#include "pneumarm/io/hw/safe_stop.hpp"
#include "pneumarm/io/hw/safety_monitor.hpp"

namespace pneumarm::io {

// how the loop runs
struct RtLoopOptions {
  double period_s = 1.8e-3;  // control period [s]
  double duration_s = 60.0;  // run length [s]: periods 0 .. round(duration / period)
  SafetyLimits limits;
  bool realtime = true;  // try mlockall and SCHED_FIFO
  int priority = 80;     // SCHED_FIFO priority (1..99)
  // sleep to each deadline; false runs the periods back to back (simulation only)
  bool paced = true;
  // install SIGINT / SIGTERM handlers for the run's duration (a signal then ends it in
  // the safe state); false leaves the handlers to the caller: a signal that a scope of
  // the caller's catches still ends the loop (runs on threads of a batch)
  bool stop_on_signal = true;
  // the plant's truth beside each row (a simulated plant's side channel), read after
  // each read of the plant; empty: NaN, as from hardware
  std::function<PlantTruth()> truth;
  // told each completed period's row (live rendering, streaming); must not block
  std::function<void(const LogRow&)> on_row;
  // told once, before the first period, why the loop runs without real-time guarantees
  std::function<void(const std::string&)> on_realtime_warning;
};

// how the loop ended
struct RtLoopResult {
  SafeStopReason reason = SafeStopReason::kCompleted;
  PlantError plant_error = PlantError::kOk;       // the plant call that failed, if any
  std::string detail;                             // what happened, for the log
  double stop_t_s = 0.0;                          // loop time of the last period [s]
  PlantError safe_state_error = PlantError::kOk;  // result of Deactivate()
  std::string safe_state_detail;
  std::vector<LogRow> rows;  // one per completed period
  JitterSummary jitter;
  std::vector<PeriodTiming> timing;  // one per completed period (zero when unpaced)
  RealtimeStatus realtime;
};

// activates `plant` (configured by the caller), runs `cycle` on it, deactivates it
RtLoopResult RunRtLoop(Plant& plant, control::ControlCycle& cycle, const RtLoopOptions& options);

}  // namespace pneumarm::io
