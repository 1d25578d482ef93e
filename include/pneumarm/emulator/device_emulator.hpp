#pragma once
// `pneumarm emulate`: the MuJoCo simulation of an experiment served as the valve/sensor
// I/O unit on the Modbus TCP register map, in real time (or in lockstep with the
// controller's commands, DeviceOptions::lockstep), so that `deploy` runs end to end on
// loopback; the physics and the unit's watchdog run on a clock thread of their own.
// Until SIGINT or SIGTERM (or --exit-after); on exit it returns what it saw, written to
// --report FILE as JSON and the run's exchanges to --timing FILE as CSV.

#include <filesystem>
#include <functional>
#include <limits>
#include <string>
#include <vector>

#include "pneumarm/config/output_target.hpp"
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/emulator/modbus_server.hpp"
#include "pneumarm/spec/field_paths.hpp"

namespace pneumarm::emulator {

// the command line of `emulate`
struct EmulatorOptions {
  std::filesystem::path experiment;       // EXPERIMENT.yaml
  // its keys set over it (emulate --set; experiment::WithValues): the plant served
  spec::KeyValues set;
  std::string listen = "127.0.0.1:1502";  // HOST:PORT, port 0 for any free port
  DeviceOptions device;
  ServerFaults faults;
  // the server's idle timeout (--idle-timeout; at least 1 s, so that a monitor polling
  // once a second keeps its connection)
  ConnectionLimits connections;
  std::filesystem::path report;  // JSON written on exit (empty: none)
  // the last run's exchanges (ExchangeTiming) as CSV, written on exit (empty: none)
  std::filesystem::path timing;
  // the emulator stops by itself after this long [s] (wall clock)
  double exit_after_s = std::numeric_limits<double>::infinity();
  // try mlockall and SCHED_FIFO, as the unit's firmware would run (warns if refused)
  bool realtime = true;
  // its SCHED_FIFO priority, below deploy's default 80 so the controller comes first
  int priority = 70;
};

// what the emulator is told while it serves
struct EmulatorCallbacks {
  // once listening (the port chosen when 0 was asked for)
  std::function<void(const std::string& host, int port)> on_listening;
  // the unit runs without real-time guarantees, or is reachable beyond loopback
  std::function<void(const std::string& warning)> on_warning;
};

// what the unit saw when it stopped
struct EmulatorResult {
  DeviceReport report;
  std::vector<ExchangeTiming> exchanges;  // the last run's
};

// the report as JSON text
std::string DeviceReportJson(const DeviceReport& report);
// the exchanges as CSV text: a header, then one row per exchange
std::string ExchangeTimingCsv(const std::vector<ExchangeTiming>& exchanges);
// the header line of ExchangeTimingCsv
inline constexpr const char* kExchangeTimingHeader = "exchange,read_run_s,write_run_s";
// the exchanges of ExchangeTimingCsv's text, read back bit for bit; throws InputError
// naming `origin` and the line for another header, a malformed row or an exchange out
// of order
std::vector<ExchangeTiming> ParseExchangeTimingCsv(const std::string& text,
                                                   const std::string& origin);
// ParseExchangeTimingCsv of a file written by emulate --timing (config::ReadInputFile)
std::vector<ExchangeTiming> ReadExchangeTimingCsv(const std::filesystem::path& file);

// what --report may replace: a report of an earlier emulator (DeviceReportJson's start)
extern const config::OutputFileKind kDeviceReportKind;
// what --timing may replace: an earlier emulator's exchanges (ExchangeTimingCsv's header)
extern const config::OutputFileKind kExchangeTimingKind;

// serves until a stop signal or exit_after_s, then writes the report and timing files.
// Throws OptionError (naming the EmulatorOptions field) for bad options or output
// paths, before serving.
EmulatorResult RunEmulator(const EmulatorOptions& options, const EmulatorCallbacks& callbacks = {});

}  // namespace pneumarm::emulator
