#pragma once
// A control cycle through the emulated unit's registers in this process, as deploy runs
// it over the network: each period a read of the input registers, the sample decoded as
// the Modbus plant decodes it, the cycle's step at k control periods, the command
// encoded and written, at the unit's times the caller gives.

#include <cstdint>
#include <functional>
#include <vector>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/io/hw/register_map.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::emulator {

// `periods` rows from `unit` (its outputs enabled by the caller's connection `from`,
// heartbeat `heartbeat` so far); period k's sample is read at read_s(k) and its command
// written at write_s(k), both the unit's clock [s]
inline std::vector<io::LogRow> LoopThroughTheRegisters(
    DeviceModel& unit, control::ControlCycle& cycle, std::size_t periods, double period_s,
    ConnectionId from, std::uint16_t heartbeat, const std::function<double(std::size_t)>& read_s,
    const std::function<double(std::size_t)>& write_s) {
  std::vector<io::LogRow> rows(periods);
  for (std::size_t k = 0; k < periods; ++k) {
    io::InputRegisters inputs{};
    unit.ReadInputs(read_s(k), inputs);
    control::Sample sample = io::ReadingOfFrame(io::DecodeSensorFrame(inputs)).sample;
    sample.t_s = static_cast<double>(k) * period_s;
    control::Telemetry telemetry;
    const double u_v = cycle.Step(sample, telemetry);
    rows[k] = io::MakeLogRow(telemetry, {});
    io::HoldingRegisters command{};
    io::EncodeCommandFrame({u_v, ++heartbeat, true}, command);
    unit.WriteHolding(write_s(k), command, from);
  }
  return rows;
}

}  // namespace pneumarm::emulator
