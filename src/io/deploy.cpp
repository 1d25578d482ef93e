#include "pneumarm/io/deploy.hpp"

#include <cmath>
#include <memory>
#include <nlohmann/json.hpp>
#include <ostream>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/input_error.hpp"
#include "pneumarm/experiment/control_cycle.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/run_log.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/modbus_tcp_plant.hpp"
#include "pneumarm/io/plant_url.hpp"
#include "pneumarm/io/rt_loop.hpp"
#include "pneumarm/io/sim_plant.hpp"
#include "pneumarm/pneumatics/cylinder.hpp"

namespace pneumarm::io {
namespace {

void CheckOptions(const DeployOptions& o, const experiment::ExperimentSpec& spec,
                  const PlantUrl& url) {
  const auto fail = [](const std::string& what) { throw InputError("deploy: " + what); };
  if (o.duration_s) {
    experiment::CheckDuration(*o.duration_s, spec.control_period_s, "deploy: --duration");
  }
  if (!(o.response_timeout_s > 0.0 && o.response_timeout_s < 10.0)) {
    fail("--timeout-ms must be in (0, 10000) ms");
  }
  if (!(o.stale_timeout_s > 0.0)) fail("--stale-ms must be > 0");
  if (o.max_overrun_streak < 1) fail("--max-overruns must be >= 1");
  if (o.priority < 1 || o.priority > 99) fail("--priority must be 1..99");
  const double stroke_m = pneumatics::Stroke_m(spec.pneumatics.cylinder);
  if (!(o.soft_limit_margin_m >= 0.0 && 2.0 * o.soft_limit_margin_m < stroke_m)) {
    fail("--soft-margin must be >= 0 m and leave part of the " + std::to_string(stroke_m) +
         " m stroke");
  }
  if (url.kind != PlantUrl::Kind::kSim &&
      spec.controller == experiment::ControllerKind::kPpvaMujoco) {
    fail(spec.file.string() +
         ": controller ppva_mujoco schedules on MuJoCo's inertia, which "
         "only --plant sim has; use ppva or spva on hardware");
  }
}

std::string Json(const RtLoopResult& r, const std::string& plant) {
  nlohmann::ordered_json j;
  j["period_us"] = r.jitter.period_us;
  j["p50_us"] = r.jitter.p50_us;
  j["p99_us"] = r.jitter.p99_us;
  j["max_us"] = r.jitter.max_us;
  j["overruns"] = r.jitter.overruns;
  j["periods"] = r.rows.size();
  j["plant"] = plant;
  j["stop_reason"] = SafeStopName(r.reason);
  j["exit_code"] = SafeStopExitCode(r.reason);
  j["stop_t_s"] = r.stop_t_s;
  j["detail"] = r.detail;
  j["safe_state"] =
      r.safe_state_error == PlantError::kOk ? "valve 0 V" : PlantErrorMessage(r.safe_state_error);
  j["mlockall"] = r.realtime.memory_locked;
  j["sched_fifo"] = r.realtime.sched_fifo;
  return j.dump(2) + "\n";
}

}  // namespace

int RunDeploy(const DeployOptions& options, std::ostream& out, std::ostream& err) {
  const PlantUrl url = ParsePlantUrl(options.plant);
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(options.experiment);
  CheckOptions(options, spec, url);
  // the outputs go to a staging folder, moved into place when written: an unwritable
  // place is refused before anything moves, and bad input leaves no folder behind
  config::StagingDir staging(options.out_dir, "deploy",
                             {spec.file, spec.robot_file, spec.model_file});

  const sim::ArmModel model = experiment::BuildArmModel(spec);
  std::unique_ptr<Plant> plant;
  if (url.kind == PlantUrl::Kind::kSim) {
    plant = std::make_unique<SimPlant>(spec, model);
  } else {
    ModbusTcpOptions mo;
    mo.host = url.host;
    mo.port = url.port;
    mo.response_timeout_s = options.response_timeout_s;
    mo.max_command_v = spec.pneumatics.valve.max_command_v;
    plant = std::make_unique<ModbusTcpPlant>(mo);
  }

  const PlantError configured = plant->Configure();
  if (configured != PlantError::kOk) {
    const std::string detail = plant->error_detail();
    if (configured == PlantError::kMapVersionMismatch) {
      throw InputError(detail + "; the valve was left at 0 V");
    }
    err << "pneumarm deploy: " << PlantErrorMessage(configured) << ": " << detail << "\n";
    return SafeStopExitCode(ReasonForPlantError(configured));
  }
  if (!options.paced && !plant->lockstep()) {
    // Configure() left the valve at 0 V with the outputs disabled
    throw InputError(
        "deploy: --unpaced runs the periods back to back, which only a "
        "simulation in lockstep follows: " +
        options.plant +
        " advances with the wall clock (use --plant sim or pneumarm emulate "
        "--lockstep); the valve was left at 0 V");
  }

  RtLoopOptions lo;
  lo.period_s = spec.control_period_s;
  lo.duration_s = options.duration_s.value_or(spec.duration_s);
  const double stroke_m = pneumatics::Stroke_m(spec.pneumatics.cylinder);
  lo.limits.min_position_m = options.soft_limit_margin_m;
  lo.limits.max_position_m = stroke_m - options.soft_limit_margin_m;
  lo.limits.stale_timeout_s = options.stale_timeout_s;
  lo.limits.max_overrun_streak = options.max_overrun_streak;
  lo.realtime = options.realtime;
  lo.priority = options.priority;
  lo.paced = options.paced;
  lo.on_realtime_warning = [&err](const std::string& why) {
    err << "pneumarm deploy: warning: running without real-time guarantees: " << why << "\n";
  };

  experiment::ControlCycle cycle(spec, model.steiner());
  out << "pneumarm deploy: " << spec.name << " on " << options.plant << ", " << lo.duration_s
      << " s at " << lo.period_s * 1e3 << " ms" << std::endl;
  const RtLoopResult result = RunRtLoop(*plant, cycle, lo);

  experiment::WriteLogCsv(staging.path() / "log.csv", result.rows);
  config::WriteFileAtomically(staging.path() / "rt.json", Json(result, options.plant));
  WriteTimingCsv(staging.path() / "timing.csv", result.timing, lo.period_s);
  staging.Commit();

  if (result.reason != SafeStopReason::kCompleted) {
    err << "pneumarm deploy: safe stop at t = " << result.stop_t_s
        << " s: " << SafeStopName(result.reason);
    if (!result.detail.empty()) err << ": " << result.detail;
    err << "\n";
  }
  if (result.safe_state_error != PlantError::kOk) {
    err << "pneumarm deploy: could not confirm the safe state: "
        << PlantErrorMessage(result.safe_state_error) << ": " << result.safe_state_detail
        << " (the unit's own watchdog centres the valve)\n";
  } else {
    out << "pneumarm deploy: valve 0 V; " << result.rows.size() << " periods, jitter p50 "
        << result.jitter.p50_us << " us, p99 " << result.jitter.p99_us << " us, max "
        << result.jitter.max_us << " us, " << result.jitter.overruns << " overruns" << std::endl;
  }
  return SafeStopExitCode(result.reason);
}

}  // namespace pneumarm::io
