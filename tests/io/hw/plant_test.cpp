// The lifecycle every Plant inherits (configure -> activate -> read/write -> deactivate),
// enforced by the base class before any transport hook runs, and the valve range
// checked before a command is sent. A recording fake stands for the transport.

#include "pneumarm/io/hw/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <set>
#include <string>
#include <vector>

namespace pneumarm::io {
namespace {

// a plant whose hooks record their calls and return what the test sets
class FakePlant final : public Plant {
 public:
  double max_command_v() const noexcept override { return 5.0; }
  bool lockstep() const noexcept override { return true; }

  std::vector<std::string> calls;
  std::vector<double> written_v;
  PlantError configure_result = PlantError::kOk;
  PlantError activate_result = PlantError::kOk;
  PlantError deactivate_result = PlantError::kOk;

  // exposes Fail for the detail-text test
  PlantError FailWith(const char* text) { return Fail(PlantError::kProtocol, "%s", text); }

 protected:
  PlantError OnConfigure() noexcept override { return Record("configure", configure_result); }
  PlantError OnActivate() noexcept override { return Record("activate", activate_result); }
  PlantError OnRead(PlantReading& reading) noexcept override {
    reading.sample.piston_position_m = 0.225;
    return Record("read", PlantError::kOk);
  }
  PlantError OnWrite(double valve_v) noexcept override {
    written_v.push_back(valve_v);
    return Record("write", PlantError::kOk);
  }
  PlantError OnDeactivate() noexcept override { return Record("deactivate", deactivate_result); }

 private:
  PlantError Record(const char* call, PlantError result) {
    calls.emplace_back(call);
    return result;
  }
};

TEST(Plant, CallsOutOfLifecycleOrderAreWrongStateAndReachNoHook) {
  FakePlant plant;
  PlantReading sample;
  EXPECT_EQ(plant.state(), PlantState::kUnconfigured);
  EXPECT_EQ(plant.Read(sample), PlantError::kWrongState);
  EXPECT_NE(std::string(plant.error_detail()).find("read"), std::string::npos);
  EXPECT_EQ(plant.Write(0.0), PlantError::kWrongState);
  EXPECT_EQ(plant.Activate(), PlantError::kWrongState);
  EXPECT_EQ(plant.Deactivate(), PlantError::kWrongState);
  EXPECT_TRUE(plant.calls.empty());

  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_STREQ(plant.error_detail(), "");  // a fresh configure clears the detail
  EXPECT_EQ(plant.Configure(), PlantError::kWrongState);
  EXPECT_EQ(plant.Read(sample), PlantError::kWrongState);  // inactive: no sample yet
  EXPECT_EQ(plant.Write(1.0), PlantError::kWrongState);

  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kActive);
  EXPECT_EQ(plant.Activate(), PlantError::kWrongState);
  EXPECT_EQ(plant.Read(sample), PlantError::kOk);
  EXPECT_EQ(sample.sample.piston_position_m, 0.225);
  EXPECT_EQ(plant.Write(1.0), PlantError::kOk);
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_EQ(plant.Write(1.0), PlantError::kWrongState);  // not after deactivate
  EXPECT_EQ(plant.calls,
            (std::vector<std::string>{"configure", "activate", "read", "write", "deactivate"}));
  // a new run may start from inactive
  EXPECT_EQ(plant.Activate(), PlantError::kOk);
}

TEST(Plant, CommandsNanOrBeyondTheValveRangeAreRejectedUnsent) {
  FakePlant plant;
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  for (double u_v : {std::nan(""), 5.0001, -5.0001, std::numeric_limits<double>::infinity()}) {
    EXPECT_EQ(plant.Write(u_v), PlantError::kCommandRejected) << u_v;
  }
  EXPECT_NE(std::string(plant.error_detail()).find("outside +-5 V"), std::string::npos)
      << plant.error_detail();
  EXPECT_TRUE(plant.written_v.empty());
  // the range's ends are valid commands
  EXPECT_EQ(plant.Write(5.0), PlantError::kOk);
  EXPECT_EQ(plant.Write(-5.0), PlantError::kOk);
  EXPECT_EQ(plant.written_v, (std::vector<double>{5.0, -5.0}));
  EXPECT_EQ(plant.state(), PlantState::kActive);  // a rejected command is not a fault
}

TEST(Plant, FailedTransitionsKeepTheStateAndDeactivateIsAttemptedAfterFaults) {
  FakePlant plant;
  plant.configure_result = PlantError::kConnectFailed;
  EXPECT_EQ(plant.Configure(), PlantError::kConnectFailed);
  EXPECT_EQ(plant.state(), PlantState::kUnconfigured);
  plant.configure_result = PlantError::kOk;
  ASSERT_EQ(plant.Configure(), PlantError::kOk);

  plant.activate_result = PlantError::kTimeout;
  EXPECT_EQ(plant.Activate(), PlantError::kTimeout);
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  // deactivate from inactive (after a failed activate) still reaches the unit
  EXPECT_EQ(plant.Deactivate(), PlantError::kOk);
  EXPECT_EQ(plant.calls.back(), "deactivate");

  plant.activate_result = PlantError::kOk;
  ASSERT_EQ(plant.Activate(), PlantError::kOk);
  // a deactivate that fails (link lost) still leaves the plant inactive: no more writes
  plant.deactivate_result = PlantError::kConnectionLost;
  EXPECT_EQ(plant.Deactivate(), PlantError::kConnectionLost);
  EXPECT_EQ(plant.state(), PlantState::kInactive);
  EXPECT_EQ(plant.Write(0.0), PlantError::kWrongState);
}

TEST(Plant, ErrorDetailIsFormattedAndTruncated) {
  FakePlant plant;
  EXPECT_EQ(plant.FailWith("short"), PlantError::kProtocol);
  EXPECT_STREQ(plant.error_detail(), "short");
  const std::string long_text(1000, 'x');
  plant.FailWith(long_text.c_str());
  EXPECT_EQ(std::strlen(plant.error_detail()), 255u);  // 256 bytes with the terminator
}

TEST(PlantErrorMessage, EveryErrorHasItsOwnMessage) {
  std::set<std::string> messages;
  for (PlantError e :
       {PlantError::kOk, PlantError::kConnectFailed, PlantError::kConnectionLost,
        PlantError::kTimeout, PlantError::kProtocol, PlantError::kMapVersionMismatch,
        PlantError::kCommandRejected, PlantError::kWrongState, PlantError::kDeviceFault}) {
    const std::string m = PlantErrorMessage(e);
    EXPECT_FALSE(m.empty());
    EXPECT_NE(m, "unknown plant error");
    messages.insert(m);
  }
  EXPECT_EQ(messages.size(), 9u);
  EXPECT_STREQ(PlantErrorMessage(PlantError::kOk), "ok");
}

}  // namespace
}  // namespace pneumarm::io
