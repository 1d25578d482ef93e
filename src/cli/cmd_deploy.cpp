// pneumarm deploy: the experiment's controller in the real-time loop against a plant.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/io/deploy.hpp"

namespace pneumarm::cli {

void RegisterDeploy(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<io::DeployOptions>();
  auto duration = std::make_shared<double>(0.0);
  auto timeout_ms = std::make_shared<double>(opt->response_timeout_s * 1e3);
  auto stale_ms = std::make_shared<double>(opt->stale_timeout_s * 1e3);
  auto no_realtime = std::make_shared<bool>(false);
  auto unpaced = std::make_shared<bool>(false);
  CLI::App* cmd = app.add_subcommand(
      "deploy",
      "Run an experiment's controller in the real-time loop against a plant; writes "
      "DIR/log.csv and DIR/rt.json. Exit codes: 0 done, 2 bad input, 3 signal, 4 link lost, "
      "5 timeout, 6 stale data, 7 overruns, 8 soft limit, 9 NaN, 10 unit fault");
  cmd->add_option("--plant", opt->plant, "sim | modbus-tcp://HOST:PORT")->capture_default_str();
  cmd->add_option("--experiment", opt->experiment, "Experiment YAML")->required();
  cmd->add_option("--out", opt->out_dir,
                  "Output folder DIR: new, empty, or an earlier pneumarm output folder")
      ->required();
  cmd->add_option("--duration", *duration,
                  "End the run after S seconds (default: the experiment's; at least one "
                  "control period, at most what the log's memory allows, see docs/errors.md)");
  cmd->add_option("--timeout-ms", *timeout_ms, "Modbus reply timeout [ms]")->capture_default_str();
  cmd->add_option("--stale-ms", *stale_ms,
                  "Safe stop when the unit's heartbeat stays unchanged this long [ms]")
      ->capture_default_str();
  cmd->add_option("--max-overruns", opt->max_overrun_streak,
                  "Safe stop after this many missed deadlines in a row")
      ->capture_default_str();
  cmd->add_option("--soft-margin", opt->soft_limit_margin_m,
                  "Soft limits this far inside the cylinder's stroke [m]")
      ->capture_default_str();
  cmd->add_option("--priority", opt->priority, "SCHED_FIFO priority")->capture_default_str();
  cmd->add_flag("--no-realtime", *no_realtime, "Do not try mlockall and SCHED_FIFO");
  cmd->add_flag("--unpaced", *unpaced,
                "Run the periods back to back, not at the control period (--plant sim, or a "
                "unit served by pneumarm emulate --lockstep)");
  cmd->callback([cmd, opt, duration, timeout_ms, stale_ms, no_realtime, unpaced, &run] {
    // given, it is checked against the experiment (NaN and negatives refused there)
    if (cmd->count("--duration") > 0) opt->duration_s = *duration;
    opt->response_timeout_s = *timeout_ms * 1e-3;
    opt->stale_timeout_s = *stale_ms * 1e-3;
    opt->realtime = !*no_realtime;
    opt->paced = !*unpaced;
    run = [opt] {
      // a stop signal before the loop begins is kept for it: a safe stop, exit 3
      const config::InterruptionScope signals;
      return io::RunDeploy(*opt, std::cout, std::cerr);
    };
  });
}

}  // namespace pneumarm::cli
