#include "pneumarm/io/hw/register_map.hpp"

#include <cmath>
#include <limits>

namespace pneumarm::io {
namespace {

// value / lsb rounded, if finite and within [lo, hi]
bool Scale(double value, double lsb, double lo, double hi, long long* raw) noexcept {
  if (!std::isfinite(value)) return false;
  const double scaled = std::nearbyint(value / lsb);
  if (!(scaled >= lo && scaled <= hi)) return false;
  *raw = static_cast<long long>(scaled);
  return true;
}

}  // namespace

bool EncodeInt32(double value, double lsb, std::uint16_t* hi_lo) noexcept {
  long long raw = 0;
  const bool ok = Scale(value, lsb, -2147483647.0, 2147483647.0, &raw);
  const auto bits = static_cast<std::uint32_t>(ok ? static_cast<std::int32_t>(raw) : kInvalidInt32);
  hi_lo[0] = static_cast<std::uint16_t>(bits >> 16);
  hi_lo[1] = static_cast<std::uint16_t>(bits & 0xFFFFu);
  return ok;
}

double DecodeInt32(const std::uint16_t* hi_lo, double lsb) noexcept {
  const std::uint32_t bits = (static_cast<std::uint32_t>(hi_lo[0]) << 16) | hi_lo[1];
  const auto raw = static_cast<std::int32_t>(bits);
  return raw == kInvalidInt32 ? std::nan("") : raw * lsb;
}

bool EncodeInt16(double value, double lsb, std::uint16_t* reg) noexcept {
  long long raw = 0;
  const bool ok = Scale(value, lsb, -32767.0, 32767.0, &raw);
  *reg = static_cast<std::uint16_t>(ok ? static_cast<std::int16_t>(raw) : kInvalidInt16);
  return ok;
}

double DecodeInt16(std::uint16_t reg, double lsb) noexcept {
  const auto raw = static_cast<std::int16_t>(reg);
  return raw == kInvalidInt16 ? std::nan("") : raw * lsb;
}

int EncodeSensorFrame(const SensorFrame& frame, InputRegisters& regs) noexcept {
  int invalid = 0;
  invalid += !EncodeInt32(frame.piston_position_m, kPositionLsb_m, &regs[kIrPistonPosition]);
  invalid += !EncodeInt32(frame.pressure_a_pa, kPressureLsb_pa, &regs[kIrPressureA]);
  invalid += !EncodeInt32(frame.pressure_b_pa, kPressureLsb_pa, &regs[kIrPressureB]);
  invalid += !EncodeInt32(frame.q3_m, kPositionLsb_m, &regs[kIrJoint3]);
  invalid += !EncodeInt32(frame.q4_rad, kAngleLsb_rad, &regs[kIrJoint4]);
  invalid += !EncodeInt16(frame.valve_applied_v, kVoltageLsb_v, &regs[kIrValveApplied]);
  regs[kIrStatus] = frame.status | (invalid > 0 ? kStatusSensorFault : 0);
  regs[kIrHeartbeat] = frame.heartbeat;
  regs[kIrMapVersion] = frame.map_version;
  return invalid;
}

SensorFrame DecodeSensorFrame(const InputRegisters& regs) noexcept {
  SensorFrame f;
  f.piston_position_m = DecodeInt32(&regs[kIrPistonPosition], kPositionLsb_m);
  f.pressure_a_pa = DecodeInt32(&regs[kIrPressureA], kPressureLsb_pa);
  f.pressure_b_pa = DecodeInt32(&regs[kIrPressureB], kPressureLsb_pa);
  f.q3_m = DecodeInt32(&regs[kIrJoint3], kPositionLsb_m);
  f.q4_rad = DecodeInt32(&regs[kIrJoint4], kAngleLsb_rad);
  f.status = regs[kIrStatus];
  f.heartbeat = regs[kIrHeartbeat];
  f.valve_applied_v = DecodeInt16(regs[kIrValveApplied], kVoltageLsb_v);
  f.map_version = regs[kIrMapVersion];
  return f;
}

bool EncodeCommandFrame(const CommandFrame& frame, HoldingRegisters& regs) noexcept {
  const bool ok = EncodeInt16(frame.valve_v, kVoltageLsb_v, &regs[kHrValveCommand]);
  regs[kHrHeartbeat] = frame.heartbeat;
  regs[kHrControl] = frame.enable ? kControlEnable : 0;
  return ok;
}

CommandFrame DecodeCommandFrame(const HoldingRegisters& regs) noexcept {
  CommandFrame f;
  f.valve_v = DecodeInt16(regs[kHrValveCommand], kVoltageLsb_v);
  f.heartbeat = regs[kHrHeartbeat];
  f.enable = (regs[kHrControl] & kControlEnable) != 0;
  return f;
}

PlantReading ReadingOfFrame(const SensorFrame& f) noexcept {
  PlantReading r;
  r.sample.piston_position_m = f.piston_position_m;
  r.sample.pressure_a_pa = f.pressure_a_pa;
  r.sample.pressure_b_pa = f.pressure_b_pa;
  r.sample.q3_m = f.q3_m;
  r.sample.q4_rad = f.q4_rad;
  r.sample.external_mass_kg = std::numeric_limits<double>::quiet_NaN();  // hardware has none
  r.heartbeat = f.heartbeat;
  r.status = f.status;
  return r;
}

}  // namespace pneumarm::io
