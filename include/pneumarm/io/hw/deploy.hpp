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
  // Modbus reply timeout [s]: about five periods (ModbusTcpOptions)
  double response_timeout_s = 0.010;
  // longest unchanged sensor heartbeat [s]: eleven periods, twice the reply timeout
  double stale_timeout_s = 0.020;
  // missed deadlines in a row before the safe stop: 18 ms without a period on time,
  // under 1 % of a 3 s move of Table 2
  int max_overrun_streak = 10;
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
