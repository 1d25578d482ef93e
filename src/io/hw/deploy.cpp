#include "pneumarm/io/hw/deploy.hpp"

#include <cmath>
#include <nlohmann/json.hpp>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/control/controller_registry.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/io/hw/safe_stop.hpp"

namespace pneumarm::io {
namespace {

void CheckOptions(const DeployOptions& o, const DeploySetup& setup, bool simulated) {
  const auto fail = [](const char* option, const std::string& problem) {
    throw OptionError("deploy", option, problem);
  };
  if (o.duration_s) {
    const std::string problem = LogDurationProblem(*o.duration_s, setup.control_period_s);
    if (!problem.empty()) fail("duration_s", problem);
  }
  if (!(o.response_timeout_s > 0.0 && o.response_timeout_s < 10.0)) {
    fail("response_timeout_s", "gives a reply timeout of " + MessageNumber(o.response_timeout_s) +
                                   " s; it must be in (0, 10) s");
  }
  if (!(o.stale_timeout_s > 0.0)) {
    fail("stale_timeout_s",
         "gives a heartbeat limit of " + MessageNumber(o.stale_timeout_s) + " s; it must be > 0 s");
  }
  if (o.max_overrun_streak < 1) {
    fail("max_overrun_streak", std::to_string(o.max_overrun_streak) + ": must be >= 1");
  }
  if (o.priority < 1 || o.priority > 99) {
    fail("priority", std::to_string(o.priority) + ": must be 1..99");
  }
  if (!(o.soft_limit_margin_m >= 0.0 && 2.0 * o.soft_limit_margin_m < setup.stroke_m)) {
    fail("soft_limit_margin_m", MessageNumber(o.soft_limit_margin_m) +
                                    " m: must be >= 0 m and leave part of the " +
                                    MessageNumber(setup.stroke_m) + " m stroke");
  }
  const control::ControllerEntry& law = control::ControllerEntryOf(setup.cycle.controller);
  if (!simulated && law.mass == control::MassSource::kExternal) {
    throw InputError(setup.file.string() + ": controller " + law.name +
                     " schedules on MuJoCo's inertia, which only the simulated plant has; "
                     "use ppva or spva on hardware");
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

RtLoopOptions DeployLoopOptions(const DeploySetup& setup, const DeployOptions& options) {
  RtLoopOptions lo;
  lo.period_s = setup.control_period_s;
  lo.duration_s = options.duration_s.value_or(setup.duration_s);
  lo.limits.min_position_m = options.soft_limit_margin_m;
  lo.limits.max_position_m = setup.stroke_m - options.soft_limit_margin_m;
  lo.limits.stale_timeout_s = options.stale_timeout_s;
  lo.limits.max_overrun_streak = options.max_overrun_streak;
  lo.realtime = options.realtime;
  lo.priority = options.priority;
  lo.paced = options.paced;
  lo.on_realtime_warning = options.on_warning;
  return lo;
}

DeployOutcome RunDeployment(Plant& plant, bool simulated, const DeploySetup& setup,
                            const DeployOptions& options) {
  CheckOptions(options, setup, simulated);
  const RtLoopOptions lo = DeployLoopOptions(setup, options);
  control::ControlCycle cycle(setup.cycle, setup.steiner);
  // the outputs go to a staging folder, moved into place when written: an unwritable
  // place is refused before anything moves, and bad input leaves no folder behind
  config::StagingDir staging(options.out_dir, "out_dir", "deploy", setup.inputs, setup.records);

  DeployOutcome outcome;
  outcome.configure_error = plant.Configure();
  if (outcome.configure_error != PlantError::kOk) {
    outcome.configure_detail = plant.error_detail();
    if (outcome.configure_error == PlantError::kMapVersionMismatch) {
      throw InputError(outcome.configure_detail + "; the valve was left at 0 V");
    }
    outcome.exit_code = SafeStopExitCode(ReasonForPlantError(outcome.configure_error));
    return outcome;
  }
  if (!options.paced && !plant.lockstep()) {
    // Configure() left the valve at 0 V with the outputs disabled
    throw OptionError(
        "deploy", "paced",
        "(the periods back to back) needs a simulation in lockstep: " + options.plant +
            " advances with the wall clock (use the simulated plant or a unit "
            "in lockstep); the valve was left at 0 V");
  }

  if (options.on_start) options.on_start(lo);
  outcome.loop = RunRtLoop(plant, cycle, lo);
  WriteLogCsv(staging.path() / "log.csv", outcome.loop.rows);
  config::WriteFileAtomically(staging.path() / "rt.json", Json(outcome.loop, options.plant));
  WriteTimingCsv(staging.path() / "timing.csv", outcome.loop.timing, lo.period_s);
  staging.Commit();
  outcome.exit_code = SafeStopExitCode(outcome.loop.reason);
  return outcome;
}

}  // namespace pneumarm::io
