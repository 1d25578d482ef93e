#include "pneumarm/io/emulator/device_emulator.hpp"

#include <cmath>
#include <nlohmann/json.hpp>
#include <ostream>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/input_error.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/io/hw/plant_url.hpp"
#include "pneumarm/io/hw/realtime.hpp"
#include "pneumarm/io/hw/stop_signal.hpp"

namespace pneumarm::io {
namespace {

// a JSON number, or null for NaN
nlohmann::ordered_json Number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
}

void CheckOptions(const EmulatorOptions& o) {
  const auto fail = [](const std::string& what) { throw InputError("emulate: " + what); };
  if (!(o.device.watchdog_timeout_s > 0.0)) fail("--watchdog-ms must be > 0");
  if (o.priority < 1 || o.priority > 99) fail("--priority must be 1..99");
  if (!(o.faults.reply_delay_s >= 0.0 && o.faults.reply_delay_s < 60.0)) {
    fail("--reply-delay-ms must be in [0, 60000)");
  }
  const double hooks[] = {o.device.freeze_heartbeat_after_s, o.device.nan_after_s,
                          o.faults.delay_after_s, o.faults.drop_after_s, o.exit_after_s};
  for (double h : hooks) {
    if (!(h >= 0.0)) fail("hook times (--*-after) must be >= 0 s");
  }
}

// what --report may replace: a report of an earlier emulator (DeviceReportJson's start)
const config::OutputFileKind kReport{"a report of pneumarm emulate", 0, "{\n  \"run_started\":"};

}  // namespace

std::string DeviceReportJson(const DeviceReport& r) {
  nlohmann::ordered_json j;
  j["run_started"] = r.run_started;
  j["run_time_s"] = r.run_time_s;
  j["reads"] = r.reads;
  j["writes"] = r.writes;
  j["refused_writes"] = r.refused_writes;
  j["last_command_v"] = Number(r.last_command_v);
  j["last_command_run_s"] = Number(r.last_command_run_s);
  j["safe_command_run_s"] = Number(r.safe_command_run_s);
  j["enabled"] = r.enabled;
  j["applied_v"] = r.applied_v;
  j["watchdog_tripped"] = r.watchdog_tripped;
  j["watchdog_trip_run_s"] = Number(r.watchdog_trip_run_s);
  j["command_fault"] = r.command_fault;
  return j.dump(2) + "\n";
}

int RunEmulator(const EmulatorOptions& options, std::ostream& out, std::ostream& err) {
  CheckOptions(options);
  if (!options.report.empty()) {
    // a report that could not be written is refused now, not after the run
    config::CheckOutputFile("--report", options.report, kReport);
    const config::AtomicFile probe(options.report);
  }
  const PlantUrl where = ParseHostPort(options.listen, "--listen", true);
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(options.experiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  DeviceModel device(spec, model, options.device);
  ModbusServer server(where.host, where.port, device, options.faults, spec.control_period_s);

  const StopSignalScope signals;
  RealtimeStatus realtime;
  if (options.realtime) realtime = EnterRealtime(options.priority);
  if (!realtime.warning.empty()) {
    err << "pneumarm emulate: warning: not real-time: " << realtime.warning << "\n";
  }
  if (!server.loopback()) {
    err << "pneumarm emulate: warning: --listen " << options.listen
        << " is reachable from other machines, and Modbus TCP has no authentication: anyone "
           "who reaches this port can read the unit, and the first to enable the outputs "
           "drives the valve; keep the unit on a dedicated network (docs/io.md)\n";
  }
  // the physics and the watchdog on their own clock, whatever the clients do (started
  // after EnterRealtime, so the thread inherits its scheduling)
  device.StartClock(spec.control_period_s);
  out << "pneumarm emulate: listening on " << where.host << ":" << server.port() << std::endl;
  const double started_s = MonotonicNow_s();
  server.Serve([&] {
    return StopSignalScope::received() != 0 || MonotonicNow_s() - started_s >= options.exit_after_s;
  });

  device.StopClock();
  if (options.realtime) LeaveRealtime(realtime);
  const DeviceReport report = device.Report(MonotonicNow_s());
  const std::string json = DeviceReportJson(report);
  if (!options.report.empty()) config::WriteFileAtomically(options.report, json);
  out << "pneumarm emulate: stopped; last valve command "
      << (std::isfinite(report.last_command_v) ? std::to_string(report.last_command_v) + " V"
                                               : std::string("none"))
      << ", valve at " << report.applied_v << " V" << std::endl;
  return 0;
}

}  // namespace pneumarm::io
