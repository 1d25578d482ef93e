#pragma once
// The real-time loop: every period, at an absolute deadline (clock_nanosleep on
// CLOCK_MONOTONIC, TIMER_ABSTIME): read the plant, check it, run the ControlCycle,
// write the command, log the row. Memory is locked and SCHED_FIFO requested when
// permitted (a warning otherwise); the log and the jitter buffer are allocated before
// the first period, nothing is allocated, thrown or printed inside it. Any fault, a
// stop signal or a streak of overruns ends the loop in the safe state (Deactivate).

#include <functional>
#include <string>
#include <vector>

#include "pneumarm/experiment/control_cycle.hpp"
#include "pneumarm/experiment/run_log.hpp"
#include "pneumarm/io/plant.hpp"
#include "pneumarm/io/realtime.hpp"
#include "pneumarm/io/rt_stats.hpp"
#include "pneumarm/io/safe_stop.hpp"
#include "pneumarm/io/safety_monitor.hpp"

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
  std::vector<experiment::LogRow> rows;  // one per completed period
  JitterSummary jitter;
  std::vector<PeriodTiming> timing;  // one per completed period (zero when unpaced)
  RealtimeStatus realtime;
};

// activates `plant` (configured by the caller), runs `cycle` on it, deactivates it
RtLoopResult RunRtLoop(Plant& plant, experiment::ControlCycle& cycle, const RtLoopOptions& options);

}  // namespace pneumarm::io
