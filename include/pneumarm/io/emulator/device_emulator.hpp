#pragma once
// `pneumarm emulate`: the MuJoCo simulation of an experiment served as the valve/sensor
// I/O unit on the Modbus TCP register map, in real time (or in lockstep with the
// controller's commands, DeviceOptions::lockstep), so that `deploy` runs end to end on
// loopback; the physics and the unit's watchdog run on a clock thread of their own.
// Until SIGINT or SIGTERM (or --exit-after); on exit it prints what it
// saw and writes it to --report FILE as JSON.

#include <filesystem>
#include <iosfwd>
#include <limits>
#include <string>

#include "pneumarm/io/emulator/device_model.hpp"
#include "pneumarm/io/emulator/modbus_server.hpp"

namespace pneumarm::io {

// the command line of `emulate`
struct EmulatorOptions {
  std::filesystem::path experiment;       // EXPERIMENT.yaml
  std::string listen = "127.0.0.1:1502";  // HOST:PORT, port 0 for any free port
  DeviceOptions device;
  ServerFaults faults;
  std::filesystem::path report;  // JSON written on exit (empty: none)
  // the emulator stops by itself after this long [s] (wall clock)
  double exit_after_s = std::numeric_limits<double>::infinity();
  // try mlockall and SCHED_FIFO, as the unit's firmware would run (warns if refused)
  bool realtime = true;
  // its SCHED_FIFO priority, below deploy's default 80 so the controller comes first
  int priority = 70;
};

// the report as JSON text
std::string DeviceReportJson(const DeviceReport& report);

// serves until a stop signal or exit_after_s; prints "listening on HOST:PORT" on `out`
// once listening, warnings on `err`;
// returns the exit code (0). Throws InputError for bad options.
int RunEmulator(const EmulatorOptions& options, std::ostream& out, std::ostream& err);

}  // namespace pneumarm::io
