#pragma once
// A deployment: a control cycle, unchanged from simulation, in the real-time loop
// against a plant (the in-process simulation or a Modbus TCP I/O unit). Writes
// DIR/log.csv (the columns of `run`), DIR/rt.json (jitter, overruns, why it stopped)
// and DIR/timing.csv; the outcome's exit code tells why it stopped (safe_stop.hpp,
// docs/io.md). Needs no MuJoCo: the Steiner parameters come with the setup.

#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <utility>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/inertia/steiner_model.hpp"
#include "pneumarm/io/hw/modbus_tcp_plant.hpp"
#include "pneumarm/io/hw/plant.hpp"
#include "pneumarm/io/hw/rt_loop.hpp"

namespace pneumarm::io {

// how to deploy; the defaults of the limits are assumptions (not from the paper),
// chosen as stated
struct DeployOptions {
  std::string plant = "sim";         // "sim" or "modbus-tcp://HOST:PORT" (for the report)
  std::filesystem::path out_dir;     // DIR
  std::optional<double> duration_s;  // ends the run early [s] (default: the setup's)
  // The three limits below are set for an ordinary Linux PC (a stock kernel, other
  // programs beside the loop, SCHED_FIFO perhaps refused): there a process is now and
  // then not scheduled for 10-30 ms, which the former 10 ms / 20 ms / 10-period limits
  // took for a fault (2 of 4 runs against the local emulator stopped within 0.5 s).
  // They stay well under the unit's own watchdog (emulate: 200 ms), so that deploy,
  // not the unit, stops a run, and the piston moves at most a few mm in the time they
  // allow. A dedicated real-time controller (PREEMPT_RT, isolated core, its own
  // network to the unit) would tighten them (docs/io.md).
  // Modbus reply timeout [s]: the plant's default, about 28 periods, above a stock
  // kernel's stalls
  double response_timeout_s = ModbusTcpOptions{}.response_timeout_s;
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
  bool paced = true;     // false: periods back to back (a plant in lockstep only)
  // told why the loop runs without real-time guarantees
  std::function<void(const std::string&)> on_warning;
  // told the loop's settings once the outputs' place is made and the plant configured,
  // just before the first period
  std::function<void(const RtLoopOptions&)> on_start;
};

// what is deployed
struct DeploySetup {
  std::string name;                // the experiment's name
  std::filesystem::path file;      // the experiment file (messages)
  control::CycleSpec cycle;        // controller and references
  inertia::SteinerParams steiner;  // the PPVA's schedule
  double control_period_s = 1.8e-3;
  double duration_s = 60.0;  // [s]
  double stroke_m = 0.45;    // the cylinder's stroke [m] (soft limits)
  // the files the run reads: the output folder may not be or contain their folders
  std::vector<std::filesystem::path> inputs;
  // further files written into DIR with the run's: how it was made (the command line's
  // DIR/set.yaml)
  config::FolderRecords records;
};

// how it ended
struct DeployOutcome {
  PlantError configure_error = PlantError::kOk;  // Configure() failed: nothing ran
  std::string configure_detail;
  RtLoopResult loop;  // the run (empty if configuring failed)
  int exit_code = 0;  // SafeStopExitCode of the reason
};

// the loop's settings for `setup` under `options`; throws OptionError (naming the
// DeployOptions field) for a bad option
RtLoopOptions DeployLoopOptions(const DeploySetup& setup, const DeployOptions& options);

// configures `plant`, runs the cycle on it, writes the outputs, returns the outcome.
// Bad input (options, a map-version mismatch, --unpaced against a wall-clock unit, a
// controller that needs the simulation on hardware) throws InputError before the run,
// with the valve left at 0 V and no output folder.
DeployOutcome RunDeployment(Plant& plant, bool simulated, const DeploySetup& setup,
                            const DeployOptions& options);

}  // namespace pneumarm::io
