// register map: round trips at the resolution, range edges, NaN and out-of-range as
// faults, the documented word order, and whole frames.

#include "pneumarm/io/hw/register_map.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

namespace pneumarm::io {
namespace {

constexpr double kNan = std::numeric_limits<double>::quiet_NaN();
constexpr double kInf = std::numeric_limits<double>::infinity();

TEST(RegisterMap, Int32RoundTripsWithinHalfACount) {
  std::mt19937_64 rng(7);
  std::uniform_real_distribution<double> position(-2.0, 2.0);
  std::uint16_t regs[2];
  for (int i = 0; i < 10000; ++i) {
    const double y = position(rng);
    ASSERT_TRUE(EncodeInt32(y, kPositionLsb_m, regs));
    EXPECT_NEAR(DecodeInt32(regs, kPositionLsb_m), y, 0.5 * kPositionLsb_m * (1 + 1e-9));
  }
}

TEST(RegisterMap, Int32IsHighWordFirstTwosComplement) {
  std::uint16_t regs[2];
  ASSERT_TRUE(EncodeInt32(0.123456, kPositionLsb_m, regs));  // 123456 = 0x0001E240
  EXPECT_EQ(regs[0], 0x0001);
  EXPECT_EQ(regs[1], 0xE240);
  ASSERT_TRUE(EncodeInt32(-1e-6, kPositionLsb_m, regs));  // -1 = 0xFFFFFFFF
  EXPECT_EQ(regs[0], 0xFFFF);
  EXPECT_EQ(regs[1], 0xFFFF);
}

TEST(RegisterMap, NanInfinityAndOutOfRangeBecomeTheInvalidCode) {
  std::uint16_t regs[2];
  for (double bad : {kNan, kInf, -kInf, 2148.0, -2148.0}) {
    EXPECT_FALSE(EncodeInt32(bad, kPositionLsb_m, regs)) << bad;
    EXPECT_EQ(regs[0], 0x8000);
    EXPECT_EQ(regs[1], 0x0000);
    EXPECT_TRUE(std::isnan(DecodeInt32(regs, kPositionLsb_m))) << bad;
  }
  std::uint16_t reg = 0;
  for (double bad : {kNan, 32.768, -32.768, 100.0}) {
    EXPECT_FALSE(EncodeInt16(bad, kVoltageLsb_v, &reg)) << bad;
    EXPECT_TRUE(std::isnan(DecodeInt16(reg, kVoltageLsb_v))) << bad;
  }
}

TEST(RegisterMap, RangeEdgesAreValidAndDistinctFromTheInvalidCode) {
  std::uint16_t reg = 0;
  ASSERT_TRUE(EncodeInt16(-32.767, kVoltageLsb_v, &reg));
  EXPECT_NEAR(DecodeInt16(reg, kVoltageLsb_v), -32.767, 1e-12);
  ASSERT_TRUE(EncodeInt16(5.0, kVoltageLsb_v, &reg));
  EXPECT_EQ(reg, 5000);
  ASSERT_TRUE(EncodeInt16(-5.0, kVoltageLsb_v, &reg));
  EXPECT_EQ(static_cast<std::int16_t>(reg), -5000);
  std::uint16_t regs[2];
  ASSERT_TRUE(EncodeInt32(2147.483647, kPositionLsb_m, regs));
  EXPECT_NEAR(DecodeInt32(regs, kPositionLsb_m), 2147.483647, 1e-9);
  ASSERT_TRUE(EncodeInt32(-2147.483647, kPositionLsb_m, regs));
  EXPECT_FALSE(std::isnan(DecodeInt32(regs, kPositionLsb_m)));
}

TEST(RegisterMap, SensorFrameRoundTrip) {
  SensorFrame in;
  in.piston_position_m = 0.312345;
  in.pressure_a_pa = 612345.0;
  in.pressure_b_pa = 101325.0;
  in.q3_m = -0.054321;
  in.q4_rad = 1.570796;
  in.status = kStatusEnabled;
  in.heartbeat = 65535;
  in.valve_applied_v = -4.321;
  InputRegisters regs{};
  EXPECT_EQ(EncodeSensorFrame(in, regs), 0);
  const SensorFrame out = DecodeSensorFrame(regs);
  EXPECT_NEAR(out.piston_position_m, in.piston_position_m, 1e-12);
  EXPECT_NEAR(out.pressure_a_pa, in.pressure_a_pa, 1e-9);
  EXPECT_NEAR(out.pressure_b_pa, in.pressure_b_pa, 1e-9);
  EXPECT_NEAR(out.q3_m, in.q3_m, 1e-12);
  EXPECT_NEAR(out.q4_rad, in.q4_rad, 1e-12);
  EXPECT_EQ(out.status, kStatusEnabled);
  EXPECT_EQ(out.heartbeat, 65535);
  EXPECT_NEAR(out.valve_applied_v, in.valve_applied_v, 1e-12);
  EXPECT_EQ(out.map_version, kRegisterMapVersion);
}

TEST(RegisterMap, AnInvalidSensorFieldIsFlaggedAndDecodesAsNan) {
  SensorFrame in;
  in.piston_position_m = kNan;
  in.pressure_b_pa = 3e9;  // beyond 2.1 GPa: not clipped
  InputRegisters regs{};
  EXPECT_EQ(EncodeSensorFrame(in, regs), 2);
  const SensorFrame out = DecodeSensorFrame(regs);
  EXPECT_TRUE(std::isnan(out.piston_position_m));
  EXPECT_TRUE(std::isnan(out.pressure_b_pa));
  EXPECT_FALSE(std::isnan(out.pressure_a_pa));
  EXPECT_TRUE(out.status & kStatusSensorFault);
}

TEST(RegisterMap, CommandFrameRoundTripAndInvalidVoltage) {
  HoldingRegisters regs{};
  ASSERT_TRUE(EncodeCommandFrame({-2.5, 42, true}, regs));
  CommandFrame out = DecodeCommandFrame(regs);
  EXPECT_NEAR(out.valve_v, -2.5, 1e-12);
  EXPECT_EQ(out.heartbeat, 42);
  EXPECT_TRUE(out.enable);
  EXPECT_FALSE(EncodeCommandFrame({kNan, 43, true}, regs));
  out = DecodeCommandFrame(regs);
  EXPECT_TRUE(std::isnan(out.valve_v));
  EXPECT_EQ(out.heartbeat, 43);
}

}  // namespace
}  // namespace pneumarm::io
