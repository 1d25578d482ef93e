#include "pneumarm/emulator/device_emulator.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <memory>
#include <optional>
#include <nlohmann/json.hpp>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/plant_url.hpp"
#include "pneumarm/io/hw/realtime.hpp"
#include "pneumarm/io/hw/stop_signal.hpp"

namespace pneumarm::emulator {
namespace {

// a JSON number, or null for NaN
nlohmann::ordered_json Number(double value) {
  return std::isfinite(value) ? nlohmann::ordered_json(value) : nlohmann::ordered_json();
}

void CheckOptions(const EmulatorOptions& o) {
  const auto fail = [](const char* option, double value, const char* problem) {
    throw OptionError("emulate", option, MessageNumber(value) + " s: " + problem);
  };
  if (!(o.device.watchdog_timeout_s > 0.0)) {
    throw OptionError("emulate", "device.watchdog_timeout_s",
                      "gives a watchdog timeout of " + MessageNumber(o.device.watchdog_timeout_s) +
                          " s; it must be > 0 s");
  }
  if (!(o.connections.idle_timeout_s >= 1.0)) {
    throw OptionError("emulate", "connections.idle_timeout_s",
                      MessageNumber(o.connections.idle_timeout_s) +
                          " s: must be >= 1 s (a monitor polling once a second keeps its "
                          "connection; inf: never)");
  }
  if (o.priority < 1 || o.priority > 99) {
    throw OptionError("emulate", "priority", std::to_string(o.priority) + ": must be 1..99");
  }
  if (!(o.faults.reply_delay_s >= 0.0 && o.faults.reply_delay_s < 60.0)) {
    throw OptionError("emulate", "faults.reply_delay_s",
                      "gives a reply delay of " + MessageNumber(o.faults.reply_delay_s) +
                          " s; it must be in [0, 60) s");
  }
  const std::pair<const char*, double> hooks[] = {
      {"device.freeze_heartbeat_after_s", o.device.freeze_heartbeat_after_s},
      {"device.nan_after_s", o.device.nan_after_s},
      {"faults.delay_after_s", o.faults.delay_after_s},
      {"faults.drop_after_s", o.faults.drop_after_s},
      {"exit_after_s", o.exit_after_s}};
  for (const auto& [option, t_s] : hooks) {
    if (!(t_s >= 0.0)) fail(option, t_s, "must be >= 0 s (a time into the run)");
  }
}


// refuses, before serving, an output file that could not be written
void CheckOutput(const char* option, const std::filesystem::path& path,
                 const config::OutputFileKind& kind) {
  if (path.empty()) return;
  config::CheckOutputFile(option, path, kind);
  const config::AtomicFile probe(path);
}

// the unit's server on `where`; a refusal to listen is the listen option's error
std::unique_ptr<ModbusServer> Listen(const EmulatorOptions& options, const io::PlantUrl& where,
                                     DeviceModel& device, double tick_s) {
  try {
    return std::make_unique<ModbusServer>(where.host, where.port, device, options.faults, tick_s,
                                          options.connections);
  } catch (const InputError& e) {
    throw OptionError("emulate", "listen", "'" + options.listen + "': " + e.what());
  }
}

}  // namespace

const config::OutputFileKind kDeviceReportKind{"a report of pneumarm emulate", 0,
                                               "{\n  \"run_started\":", ""};
const config::OutputFileKind kExchangeTimingKind{"an exchange timing file of pneumarm emulate", 0,
                                                 std::string(kExchangeTimingHeader) + "\n", ""};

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
  j["clock_ticks"] = r.clock_ticks;
  j["clock_late_max_s"] = r.clock_late_max_s;
  j["exchanges_recorded"] = r.exchanges_recorded;
  j["exchanges_dropped"] = r.exchanges_dropped;
  j["connections_timed_out"] = r.connections_timed_out;
  j["connections_evicted"] = r.connections_evicted;
  return j.dump(2) + "\n";
}

std::string ExchangeTimingCsv(const std::vector<ExchangeTiming>& exchanges) {
  std::string text = std::string(kExchangeTimingHeader) + "\n";
  text.reserve(text.size() + 40 * exchanges.size());
  char line[96];
  for (std::size_t i = 0; i < exchanges.size(); ++i) {
    // run times that read back bit for bit (a replay repeats the run exactly); a write
    // without a read since the previous one has no read time
    const ExchangeTiming& e = exchanges[i];
    if (std::isnan(e.read_run_s)) {
      std::snprintf(line, sizeof(line), "%zu,,%.17g\n", i, e.write_run_s);
    } else {
      std::snprintf(line, sizeof(line), "%zu,%.17g,%.17g\n", i, e.read_run_s, e.write_run_s);
    }
    text += line;
  }
  return text;
}

std::vector<ExchangeTiming> ParseExchangeTimingCsv(const std::string& text,
                                                   const std::string& origin) {
  const std::vector<config::CsvRecord> records = config::ParseCsv(text, origin);
  if (records.empty() || records.front().line != 1 ||
      records.front().text != kExchangeTimingHeader) {
    throw InputError(origin + ": line 1: " + (records.empty() ? "empty; " : "") +
                     "expected the header '" + std::string(kExchangeTimingHeader) + "'");
  }
  std::vector<ExchangeTiming> exchanges;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const config::CsvRecord& record = records[r];
    const auto fail = [&](const std::string& what) {
      throw InputError(origin + ": line " + std::to_string(record.line) + ": " + what);
    };
    // a full-precision run time [s]; an empty field is NaN when `may_be_empty`
    const auto number = [&](const std::string& field, bool may_be_empty) {
      if (field.empty() && may_be_empty) return std::numeric_limits<double>::quiet_NaN();
      const std::optional<double> value = config::ParseNumber(field);
      if (!value || !std::isfinite(*value)) fail("'" + field + "' is not a run time in seconds");
      return *value;
    };
    if (record.cells.size() != 3) fail("expected three fields: exchange,read_run_s,write_run_s");
    if (record.cells[0] != std::to_string(exchanges.size())) {
      fail("expected exchange " + std::to_string(exchanges.size()));
    }
    ExchangeTiming e;
    e.read_run_s = number(record.cells[1], true);
    e.write_run_s = number(record.cells[2], false);
    exchanges.push_back(e);
  }
  return exchanges;
}

std::vector<ExchangeTiming> ReadExchangeTimingCsv(const std::filesystem::path& file) {
  return ParseExchangeTimingCsv(config::ReadInputFile(file, "exchange timing"), file.string());
}

EmulatorResult RunEmulator(const EmulatorOptions& options, const EmulatorCallbacks& callbacks) {
  CheckOptions(options);
  CheckOutput("report", options.report, kDeviceReportKind);
  CheckOutput("timing", options.timing, kExchangeTimingKind);
  if (!options.report.empty() && !options.timing.empty() &&
      std::filesystem::weakly_canonical(options.report) ==
          std::filesystem::weakly_canonical(options.timing)) {
    throw OptionError("emulate", "timing",
                      "'" + options.timing.string() + "': is the report's file as well");
  }
  const auto warn = [&](const std::string& text) {
    if (callbacks.on_warning) callbacks.on_warning(text);
  };
  const io::PlantUrl where = io::ParseHostPort(options.listen, "listen", true);
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(options.experiment, options.set);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  DeviceModel device(spec, model, options.device);
  const std::unique_ptr<ModbusServer> listening =
      Listen(options, where, device, spec.control_period_s);
  ModbusServer& server = *listening;

  const io::StopSignalScope signals;
  io::RealtimeStatus realtime;
  if (options.realtime) realtime = io::EnterRealtime(options.priority);
  if (!realtime.warning.empty()) warn("not real-time: " + realtime.warning);
  if (!server.loopback()) {
    warn("the unit listens on " + options.listen +
         ", reachable from other machines, and Modbus TCP has no authentication: anyone "
         "who reaches this port can read the unit, and the first to enable the outputs "
         "drives the valve; keep the unit on a dedicated network (docs/io.md)");
  }
  // the physics and the watchdog on their own clock, whatever the clients do (started
  // after EnterRealtime, so the thread inherits its scheduling)
  device.StartClock(spec.control_period_s);
  if (callbacks.on_listening) callbacks.on_listening(where.host, server.port());
  const double started_s = MonotonicNow_s();
  server.Serve([&] {
    return io::StopSignalScope::received() != 0 ||
           MonotonicNow_s() - started_s >= options.exit_after_s;
  });

  device.StopClock();
  if (options.realtime) io::LeaveRealtime(realtime);
  EmulatorResult result{device.Report(MonotonicNow_s()), device.Exchanges()};
  result.report.connections_timed_out = server.counts().timed_out;
  result.report.connections_evicted = server.counts().evicted;
  if (!options.report.empty()) {
    config::WriteFileAtomically(options.report, DeviceReportJson(result.report));
  }
  if (!options.timing.empty()) {
    config::WriteFileAtomically(options.timing, ExchangeTimingCsv(result.exchanges));
  }
  return result;
}

}  // namespace pneumarm::emulator
