// pneumarm deploy: the experiment's controller in the real-time loop against a plant.

#include <iostream>
#include <memory>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/spec/steiner_file.hpp"
#include "pneumarm/io/hw/deploy.hpp"
#include "pneumarm/io/hw/modbus_tcp_plant.hpp"
#include "pneumarm/io/hw/plant_url.hpp"
#include "pneumarm/io/hw/safe_stop.hpp"
#include "pneumarm/pneumatics/cylinder.hpp"
#include "pneumarm/sim/sim_plant.hpp"

namespace pneumarm::cli {
namespace {

struct DeployFlags {
  io::DeployOptions options;
  std::filesystem::path experiment;  // EXPERIMENT.yaml
  std::filesystem::path steiner;     // exported Steiner parameters (hardware plants)
  SetOption set;                     // --set KEY=VALUE
};

// prints how the run ended; returns its exit code
int Report(const io::DeployOutcome& outcome) {
  if (outcome.configure_error != io::PlantError::kOk) {
    std::cerr << "pneumarm deploy: " << io::PlantErrorMessage(outcome.configure_error) << ": "
              << outcome.configure_detail << "\n";
    return outcome.exit_code;
  }
  const io::RtLoopResult& r = outcome.loop;
  if (r.reason != io::SafeStopReason::kCompleted) {
    std::cerr << "pneumarm deploy: safe stop at t = " << r.stop_t_s
              << " s: " << io::SafeStopName(r.reason);
    if (!r.detail.empty()) std::cerr << ": " << r.detail;
    std::cerr << "\n";
  }
  if (r.safe_state_error != io::PlantError::kOk) {
    std::cerr << "pneumarm deploy: could not confirm the safe state: "
              << io::PlantErrorMessage(r.safe_state_error) << ": " << r.safe_state_detail
              << " (the unit's own watchdog centres the valve)\n";
  } else {
    std::cout << "pneumarm deploy: valve 0 V; " << r.rows.size() << " periods, jitter p50 "
              << r.jitter.p50_us << " us, p99 " << r.jitter.p99_us << " us, max " << r.jitter.max_us
              << " us, " << r.jitter.overruns << " overruns" << std::endl;
  }
  return outcome.exit_code;
}

int Deploy(DeployFlags& flags) {
  io::DeployOptions& o = flags.options;
  const io::PlantUrl url = io::ParsePlantUrl(o.plant);
  const bool simulated = url.kind == io::PlantUrl::Kind::kSim;
  // on hardware the spec is read without its MJCF: nothing compiles, no model is opened
  const experiment::KeyValues set = flags.set.Values();
  const experiment::ExperimentSpec spec =
      simulated ? experiment::LoadExperiment(flags.experiment, set)
                : experiment::ReadExperimentSpec(flags.experiment, set);

  io::DeploySetup setup;
  setup.name = spec.name;
  setup.file = spec.file;
  setup.cycle = experiment::CycleSpecOf(spec);
  setup.control_period_s = spec.control_period_s;
  setup.duration_s = spec.duration_s;
  setup.stroke_m = pneumatics::Stroke_m(spec.pneumatics.cylinder);
  setup.inputs = {spec.file, spec.robot_file};
  if (simulated) setup.inputs.push_back(spec.model_file);
  setup.records = flags.set.Records(flags.experiment);
  o.on_warning = [](const std::string& why) {
    std::cerr << "pneumarm deploy: warning: running without real-time guarantees: " << why << "\n";
  };
  o.on_start = [&spec, &o](const io::RtLoopOptions& lo) {
    std::cout << "pneumarm deploy: " << spec.name << " on " << o.plant << ", " << lo.duration_s
              << " s at " << lo.period_s * 1e3 << " ms" << std::endl;
  };

  if (simulated) {
    // the simulation in process: MuJoCo's model gives the Steiner parameters
    const sim::ArmModel model = experiment::BuildArmModel(spec);
    setup.steiner = model.steiner();
    sim::SimPlant plant(model, experiment::SimPlantConfigOf(spec));
    return Report(io::RunDeployment(plant, true, setup, o));
  }
  // hardware: no MuJoCo on this path; the Steiner parameters exported from the MJCF
  setup.steiner = spec::ReadSteinerFile(flags.steiner);
  setup.inputs.push_back(flags.steiner);
  io::ModbusTcpOptions mo;
  mo.host = url.host;
  mo.port = url.port;
  mo.response_timeout_s = o.response_timeout_s;
  mo.max_command_v = spec.pneumatics.valve.max_command_v;
  io::ModbusTcpPlant plant(mo);
  return Report(io::RunDeployment(plant, false, setup, o));
}

}  // namespace

void RegisterDeploy(CLI::App& app, Runner& run) {
  auto flags = std::make_shared<DeployFlags>();
  flags->steiner = config::DataPath("config/steiner.yaml");
  io::DeployOptions* opt = &flags->options;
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
  cmd->add_option("--experiment", flags->experiment, "Experiment YAML")->required();
  AddSetOption(cmd, flags->set);
  cmd->add_option("--steiner", flags->steiner,
                  "Steiner parameters exported from the MJCF (pneumarm inertia --export-steiner), "
                  "for hardware plants")
      ->capture_default_str();
  AddOutputOption(cmd, "--out", opt->out_dir,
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
  cmd->callback([cmd, flags, opt, duration, timeout_ms, stale_ms, no_realtime, unpaced, &run] {
    // given, it is checked against the experiment (NaN and negatives refused there)
    if (cmd->count("--duration") > 0) opt->duration_s = *duration;
    opt->response_timeout_s = *timeout_ms * 1e-3;
    opt->stale_timeout_s = *stale_ms * 1e-3;
    opt->realtime = !*no_realtime;
    opt->paced = !*unpaced;
    run = NamingFlags({{"plant", "--plant"},
                       {"out_dir", "--out"},
                       {"duration_s", "--duration"},
                       {"response_timeout_s", "--timeout-ms"},
                       {"stale_timeout_s", "--stale-ms"},
                       {"max_overrun_streak", "--max-overruns"},
                       {"soft_limit_margin_m", "--soft-margin"},
                       {"priority", "--priority"},
                       {"paced", "--unpaced"}},
                      [flags] {
                        // a stop signal before the loop begins is kept for it: a safe
                        // stop, exit 3
                        const config::InterruptionScope signals;
                        return Deploy(*flags);
                      });
  });
}

}  // namespace pneumarm::cli
