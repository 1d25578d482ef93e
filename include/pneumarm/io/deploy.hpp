#pragma once
// `pneumarm deploy`: the experiment's controller, unchanged, in the real-time loop
// against a plant (the in-process simulation or a Modbus TCP I/O unit). Writes
// DIR/log.csv (the columns of `run`) and DIR/rt.json (jitter, overruns, why it
// stopped); the exit code tells why it stopped (safe_stop.hpp, docs/io.md).

#include <filesystem>
#include <iosfwd>
#include <optional>
#include <string>

namespace pneumarm::io {

// the command line of `deploy`; the defaults of the limits are assumptions (not from
// the paper), chosen as stated
struct DeployOptions {
  std::string plant = "sim";         // "sim" or "modbus-tcp://HOST:PORT"
  std::filesystem::path experiment;  // EXPERIMENT.yaml
  std::filesystem::path out_dir;     // DIR
  std::optional<double> duration_s;  // ends the run early [s] (default: the experiment's)
  // The three limits below are set for an ordinary Linux PC (a stock kernel, other
  // programs beside the loop, SCHED_FIFO perhaps refused): there a process is now and
  // then not scheduled for 10-30 ms, which the former 10 ms / 20 ms / 10-period limits
  // took for a fault (2 of 4 runs against the local emulator stopped within 0.5 s).
  // They stay well under the unit's own watchdog (emulate: 200 ms), so that deploy,
  // not the unit, stops a run, and the piston moves at most a few mm in the time they
  // allow. A dedicated real-time controller (PREEMPT_RT, isolated core, its own
  // network to the unit) would tighten them (docs/io.md).
  // Modbus reply timeout [s]: about 28 periods, above a stock kernel's stalls
  double response_timeout_s = 0.050;
  // longest unchanged sensor heartbeat [s]: twice the reply timeout, so that one
  // late reply is a timeout, not stale data
  double stale_timeout_s = 0.100;
  // missed deadlines in a row before the safe stop: 50 periods, 90 ms without a period
  // on time, 3 % of a 3 s move of Table 2
  int max_overrun_streak = 50;
  // soft limits this far inside the cylinder's stroke [m], so the loop stops first
  double soft_limit_margin_m = 0.005;
  bool realtime = true;  // try mlockall and SCHED_FIFO
  int priority = 80;     // SCHED_FIFO priority, above the emulator's 70
  bool paced = true;     // false: periods back to back (--plant sim only)
};

// runs a deployment; returns the exit code. Bad input (experiment, URL, map version,
// a controller that needs the simulation on hardware) throws InputError with the
// valve left at 0 V.
int RunDeploy(const DeployOptions& options, std::ostream& out, std::ostream& err);

}  // namespace pneumarm::io
