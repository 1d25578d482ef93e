// the Modbus TCP plant against the Modbus server and the emulated unit in this
// process (a server thread on a free loopback port): the lifecycle, the registers
// across the wire, a map-version mismatch, an unreachable unit, a host name that does
// not resolve (said so, not "connection refused"), a reply timeout and
// the safe command that still reaches the unit after it. Nothing here depends on how
// fast either side is scheduled: the lifecycle runs against the lockstep unit (whose
// state moves only with the commands), timeouts are judged against replies held back
// far longer than any deadline the test sets.

#include "pneumarm/io/hw/modbus_tcp_plant.hpp"

#include <gtest/gtest.h>

#include <cmath>

#include "../../emulator/served_unit.hpp"

namespace pneumarm::io {
namespace {

// the emulated unit these tests talk to (emulator/)
using emulator::DeviceOptions;
using emulator::DeviceReport;
using emulator::MonotonicNow_s;
using emulator::ServerFaults;
using emulator::Unit;

ModbusTcpOptions To(const Unit& unit) {
  ModbusTcpOptions o;
  o.port = unit.port();
  o.response_timeout_s = 0.2;  // generous: this test checks function, not speed
  return o;
}

TEST(ModbusTcpPlant, ReadsAndWritesTheUnitThroughTheLifecycle) {
  // in lockstep: on the wall clock the unit's physics (and its valve_applied_v after a
  // write) depend on when the server thread runs, which a busy machine delays
  DeviceOptions device;
  device.lockstep = true;
  Unit unit(device, ServerFaults{});
  ModbusTcpPlant plant(To(unit));
  PlantReading s;
  EXPECT_EQ(plant.Read(s), PlantError::kWrongState);
  ASSERT_EQ(plant.Configure(), PlantError::kOk) << plant.error_detail();
  EXPECT_EQ(plant.Write(1.0), PlantError::kWrongState);
  ASSERT_EQ(plant.Activate(), PlantError::kOk) << plant.error_detail();
  ASSERT_EQ(plant.Read(s), PlantError::kOk) << plant.error_detail();
  EXPECT_NEAR(s.sample.piston_position_m, 0.13, 1e-4);
  EXPECT_NEAR(s.sample.q4_rad, 2.817, 1e-4);  // held by its servo (observed sag: 9e-6 rad)
  EXPECT_TRUE(s.status & kStatusEnabled);
  EXPECT_TRUE(plant.lockstep());
  EXPECT_TRUE(std::isnan(s.sample.external_mass_kg));  // hardware knows no MuJoCo inertia
  const std::uint16_t first = s.heartbeat;
  ASSERT_EQ(plant.Write(-1.25), PlantError::kOk) << plant.error_detail();
  ASSERT_EQ(plant.Read(s), PlantError::kOk);
  EXPECT_NE(s.heartbeat, first);
  EXPECT_DOUBLE_EQ(DecodeSensorFrame(plant.inputs()).valve_applied_v, -1.25);
  // beyond the valve's range: refused by the plant, not sent
  EXPECT_EQ(plant.Write(5.01), PlantError::kCommandRejected);
  EXPECT_EQ(plant.Write(std::nan("")), PlantError::kCommandRejected);
  ASSERT_EQ(plant.Deactivate(), PlantError::kOk);
  unit.Stop();
  const DeviceReport r = unit.Report();
  EXPECT_EQ(r.last_command_v, 0.0);
  EXPECT_FALSE(r.enabled);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_FALSE(r.command_fault);
}

TEST(ModbusTcpPlant, AnotherMapVersionIsRefusedAndTheValveLeftSafe) {
  DeviceOptions device;
  device.map_version = kRegisterMapVersion + 1;
  Unit unit(device, ServerFaults{});
  ModbusTcpPlant plant(To(unit));
  EXPECT_EQ(plant.Configure(), PlantError::kMapVersionMismatch);
  EXPECT_NE(std::string(plant.error_detail()).find("version 2"), std::string::npos)
      << plant.error_detail();
  unit.Stop();
  EXPECT_EQ(unit.Report().last_command_v, 0.0);
  EXPECT_FALSE(unit.Report().enabled);
}

TEST(ModbusTcpPlant, AnUnreachableUnitFailsToConnect) {
  int port = 0;
  {
    Unit unit(DeviceOptions{}, ServerFaults{});
    port = unit.port();
  }
  ModbusTcpOptions o;
  o.port = port;  // nobody listens there any more
  ModbusTcpPlant plant(o);
  EXPECT_EQ(plant.Configure(), PlantError::kConnectFailed);
  EXPECT_NE(std::string(plant.error_detail()).find(std::to_string(port)), std::string::npos);
}

TEST(ModbusTcpPlant, AHostThatDoesNotResolveIsSaidSo) {
  // .invalid never resolves (RFC 6761); libmodbus calls it "Connection refused"
  ModbusTcpOptions o;
  o.host = "nosuchhost.invalid";
  o.port = 1502;
  ModbusTcpPlant plant(o);
  EXPECT_EQ(plant.Configure(), PlantError::kConnectFailed);
  const std::string detail = plant.error_detail();
  EXPECT_EQ(detail.rfind("modbus-tcp://nosuchhost.invalid:1502: the host 'nosuchhost.invalid' "
                         "does not resolve to an address (",
                         0),
            0u)
      << detail;
  EXPECT_EQ(detail.find("refused"), std::string::npos) << detail;
}

TEST(ModbusTcpPlant, ALateReplyIsATimeoutAndTheSafeCommandStillArrives) {
  ServerFaults faults;
  faults.reply_delay_s = 30.0;  // never within this test
  faults.delay_after_s = 0.0;
  DeviceOptions device;
  device.watchdog_timeout_s = 10.0;  // only the plant's safe command may centre the valve
  Unit unit(device, faults);
  ModbusTcpOptions o = To(unit);
  o.response_timeout_s = 0.020;
  ModbusTcpPlant plant(o);
  ASSERT_EQ(plant.Configure(), PlantError::kOk) << plant.error_detail();
  // the enabling write reaches the unit, its reply comes too late
  EXPECT_EQ(plant.Activate(), PlantError::kTimeout);
  const double t0 = MonotonicNow_s();
  plant.Deactivate();
  const double took_s = MonotonicNow_s() - t0;
  unit.Stop();
  const DeviceReport r = unit.Report();
  EXPECT_EQ(r.last_command_v, 0.0);
  EXPECT_FALSE(r.enabled);
  EXPECT_EQ(r.applied_v, 0.0);
  // one timeout for the flushed write, one for the reconnection's: it never waited for
  // a held-back reply (a generous bound, far below the 30 s delay)
  EXPECT_LT(took_s, 10.0);
}

}  // namespace
}  // namespace pneumarm::io
