// pneumarm emulate: the simulation served as the valve/sensor I/O unit over Modbus TCP.

#include <cmath>
#include <iostream>
#include <memory>
#include <string>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/emulator/device_emulator.hpp"

namespace pneumarm::cli {

void RegisterEmulate(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<emulator::EmulatorOptions>();
  auto watchdog_ms = std::make_shared<double>(opt->device.watchdog_timeout_s * 1e3);
  auto delay_ms = std::make_shared<double>(0.0);
  auto map_version = std::make_shared<int>(opt->device.map_version);
  auto set = std::make_shared<SetOption>();
  CLI::App* cmd = app.add_subcommand(
      "emulate",
      "Serve an experiment's simulation as the valve/sensor I/O unit on the Modbus TCP "
      "register map (docs/register_map.md), in real time, until SIGINT/SIGTERM");
  cmd->add_option("experiment", opt->experiment, "Experiment YAML")->required();
  AddSetOption(cmd, *set);
  cmd->add_option("--listen", opt->listen,
                  "HOST:PORT to listen on (loopback by default; port 0: any free port). "
                  "Modbus TCP has no authentication: beyond loopback, a dedicated network only "
                  "(it warns on start)")
      ->capture_default_str();
  cmd->add_option("--watchdog-ms", *watchdog_ms,
                  "Centre the valve when the controller's heartbeat stops this long [ms]")
      ->capture_default_str();
  AddOutputOption(
      cmd, "--report", opt->report,
      "Write what the unit saw (last valve command, watchdog) to this JSON file on exit");
  AddOutputOption(cmd, "--timing", opt->timing,
                  "Write the last run's exchanges (when each sample was served and each "
                  "command came, in run time) to this CSV file on exit");
  cmd->add_option("--exit-after", opt->exit_after_s, "Stop by itself after S seconds");
  cmd->add_option("--idle-timeout", opt->connections.idle_timeout_s,
                  "Close a connection that sends no complete request for S seconds (at least "
                  "1; inf: never); when all 16 slots are taken, a newcomer replaces the "
                  "longest silent connection, never the one that enabled the outputs")
      ->capture_default_str();
  cmd->add_option("--freeze-heartbeat-after", opt->device.freeze_heartbeat_after_s,
                  "Test hook: the sensor heartbeat stops changing S seconds into the run");
  cmd->add_option("--nan-after", opt->device.nan_after_s,
                  "Test hook: the piston position is NaN from S seconds into the run");
  cmd->add_option("--reply-delay-ms", *delay_ms, "Test hook: replies sent N ms late ...");
  cmd->add_option("--delay-after", opt->faults.delay_after_s,
                  "... from S seconds into the run (default: from the start)");
  cmd->add_option("--drop-after", opt->faults.drop_after_s,
                  "Test hook: every connection closed S seconds into the run");
  cmd->add_flag("--lockstep", opt->device.lockstep,
                "Advance the simulation one control period per valve command instead of with "
                "the wall clock: the run is the in-process run whatever the scheduling delays "
                "(deploy may then run --unpaced); real hardware does not do this");
  auto no_realtime = std::make_shared<bool>(false);
  cmd->add_flag("--no-realtime", *no_realtime, "Do not try mlockall and SCHED_FIFO");
  cmd->add_option("--priority", opt->priority, "SCHED_FIFO priority")->capture_default_str();
  cmd->add_option("--map-version", *map_version,
                  "Test hook: the register map version the unit claims")
      ->check(CLI::Range(0, 65535));
  cmd->callback([opt, watchdog_ms, delay_ms, map_version, no_realtime, set, &run] {
    opt->realtime = !*no_realtime;
    opt->device.watchdog_timeout_s = *watchdog_ms * 1e-3;
    opt->faults.reply_delay_s = *delay_ms * 1e-3;
    if (*delay_ms > 0.0 && !std::isfinite(opt->faults.delay_after_s)) {
      opt->faults.delay_after_s = 0.0;
    }
    opt->device.map_version = static_cast<std::uint16_t>(*map_version);
    run = NamingFlags({{"listen", "--listen"},
                       {"report", "--report"},
                       {"timing", "--timing"},
                       {"device.watchdog_timeout_s", "--watchdog-ms"},
                       {"priority", "--priority"},
                       {"faults.reply_delay_s", "--reply-delay-ms"},
                       {"device.freeze_heartbeat_after_s", "--freeze-heartbeat-after"},
                       {"device.nan_after_s", "--nan-after"},
                       {"faults.delay_after_s", "--delay-after"},
                       {"faults.drop_after_s", "--drop-after"},
                       {"exit_after_s", "--exit-after"},
                       {"connections.idle_timeout_s", "--idle-timeout"}},
                      [opt, set] {
                        // a stop signal while the unit starts is kept: it stops as soon as it
                        // serves
                        const config::InterruptionScope signals;
                        opt->set = set->Values();
                        emulator::EmulatorCallbacks callbacks;
                        callbacks.on_listening = [](const std::string& host, int port) {
                          std::cout << "pneumarm emulate: listening on " << host << ":" << port
                                    << std::endl;
                        };
                        callbacks.on_warning = [](const std::string& text) {
                          std::cerr << "pneumarm emulate: warning: " << text << std::endl;
                        };
                        const emulator::DeviceReport report = emulator::RunEmulator(*opt, callbacks).report;
                        std::cout << "pneumarm emulate: stopped; last valve command "
                                  << (std::isfinite(report.last_command_v)
                                          ? std::to_string(report.last_command_v) + " V"
                                          : std::string("none"))
                                  << ", valve at " << report.applied_v << " V" << std::endl;
                        return 0;
                      });
  });
}

}  // namespace pneumarm::cli
