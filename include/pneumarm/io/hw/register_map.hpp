#pragma once
// The Modbus register map of the valve/sensor I/O unit (docs/register_map.md), version
// kRegisterMapVersion. Physical values travel as scaled integers; every field has one
// code reserved for "invalid", so a NaN or an out-of-range value arrives as a fault
// (decoded as NaN) instead of being clipped to a plausible number. 32-bit fields take
// two registers, high word first (Modbus's big-endian convention).

#include <array>
#include <cstdint>

#include "pneumarm/io/hw/plant.hpp"

namespace pneumarm::io {

// the map version this build speaks; the unit publishes its own in kIrMapVersion
inline constexpr std::uint16_t kRegisterMapVersion = 1;

// input registers (function 0x04), all read in one request from address 0
inline constexpr int kIrPistonPosition = 0;  // 2 regs: int32, 1 um per count
inline constexpr int kIrPressureA = 2;       // 2 regs: int32, 1 Pa per count, absolute
inline constexpr int kIrPressureB = 4;       // 2 regs: int32, 1 Pa per count, absolute
inline constexpr int kIrJoint3 = 6;          // 2 regs: int32, 1 um per count
inline constexpr int kIrJoint4 = 8;          // 2 regs: int32, 1 urad per count
inline constexpr int kIrStatus = 10;         // status word, kStatus* bits
inline constexpr int kIrHeartbeat = 11;      // uint16, +1 per sensor sample, wraps
inline constexpr int kIrValveApplied = 12;   // int16, 1 mV per count: what the valve gets
inline constexpr int kIrMapVersion = 13;     // uint16, kRegisterMapVersion
inline constexpr int kInputRegisterCount = 14;

// holding registers (functions 0x03, 0x06, 0x10), all written in one request from 0
inline constexpr int kHrValveCommand = 0;  // int16, 1 mV per count
inline constexpr int kHrHeartbeat = 1;     // uint16, the controller's, +1 per period
inline constexpr int kHrControl = 2;       // control word, kControl* bits
inline constexpr int kHoldingRegisterCount = 3;

// status word bits
inline constexpr std::uint16_t kStatusEnabled = 1u << 0;       // outputs enabled
inline constexpr std::uint16_t kStatusWatchdogTrip = 1u << 1;  // unit centred the valve
inline constexpr std::uint16_t kStatusSensorFault = 1u << 2;   // a sensor field is invalid
inline constexpr std::uint16_t kStatusCommandFault = 1u << 3;  // invalid command rejected
// a simulated unit in lockstep: its physics advance one control period per command
// write, not with the wall clock (pneumarm emulate --lockstep)
inline constexpr std::uint16_t kStatusLockstep = 1u << 4;

// control word bits
inline constexpr std::uint16_t kControlEnable = 1u << 0;  // drive the valve; 0: centred

// scale of each field [SI unit per count]
inline constexpr double kPositionLsb_m = 1e-6;
inline constexpr double kPressureLsb_pa = 1.0;
inline constexpr double kAngleLsb_rad = 1e-6;
inline constexpr double kVoltageLsb_v = 1e-3;

// the invalid code of each integer type
inline constexpr std::int32_t kInvalidInt32 = INT32_MIN;
inline constexpr std::int16_t kInvalidInt16 = INT16_MIN;

using InputRegisters = std::array<std::uint16_t, kInputRegisterCount>;
using HoldingRegisters = std::array<std::uint16_t, kHoldingRegisterCount>;

// value / lsb rounded into two registers; NaN or out of the int32 range writes the
// invalid code and returns false
bool EncodeInt32(double value, double lsb, std::uint16_t* hi_lo) noexcept;
// the value of two registers [SI], NaN for the invalid code
double DecodeInt32(const std::uint16_t* hi_lo, double lsb) noexcept;
// value / lsb rounded into -32767..32767; otherwise the invalid code and false
bool EncodeInt16(double value, double lsb, std::uint16_t* reg) noexcept;
// the value of one signed register [SI], NaN for the invalid code
double DecodeInt16(std::uint16_t reg, double lsb) noexcept;

// what the unit publishes, in SI units (NaN marks an invalid field)
struct SensorFrame {
  double piston_position_m = 0.0;
  double pressure_a_pa = 0.0;  // absolute
  double pressure_b_pa = 0.0;  // absolute
  double q3_m = 0.0;
  double q4_rad = 0.0;
  std::uint16_t status = 0;      // kStatus* bits
  std::uint16_t heartbeat = 0;   // sensor sample counter
  double valve_applied_v = 0.0;  // after the unit's own watchdog
  std::uint16_t map_version = kRegisterMapVersion;
};

// encodes a frame; a field that cannot be represented gets its invalid code and sets
// kStatusSensorFault in the encoded status. Returns the number of such fields.
int EncodeSensorFrame(const SensorFrame& frame, InputRegisters& regs) noexcept;
// decodes a frame (invalid fields become NaN)
SensorFrame DecodeSensorFrame(const InputRegisters& regs) noexcept;
// the reading a frame carries: its sample (no external mass: NaN), heartbeat, status
PlantReading ReadingOfFrame(const SensorFrame& frame) noexcept;

// what the controller writes every period
struct CommandFrame {
  double valve_v = 0.0;         // valve command [V]
  std::uint16_t heartbeat = 0;  // +1 per period
  bool enable = false;          // outputs enabled
};

// encodes a command; false (and the invalid voltage code) if valve_v is NaN or
// outside the int16 range
bool EncodeCommandFrame(const CommandFrame& frame, HoldingRegisters& regs) noexcept;
// decodes a command (an invalid voltage becomes NaN)
CommandFrame DecodeCommandFrame(const HoldingRegisters& regs) noexcept;

}  // namespace pneumarm::io
