// The lifecycle every Plant inherits (configure -> activate -> read/write -> deactivate),
// enforced by the base class before any transport hook runs, and the valve range
// checked before a command is sent. A recording fake stands for the transport.

#include "pneumarm/io/hw/plant.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <limits>
#include <new>
#include <set>
#include <stdexcept>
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

// a plant whose hook of one lifecycle step throws what the test chooses, as MuJoCo's
// error handler (a C++ exception out of mj_forward) or an allocation can
class ThrowingPlant final : public Plant {
 public:
  enum class What { kRuntimeError, kBadAlloc, kNotAnException };
  ThrowingPlant(std::string step, What what) : step_(std::move(step)), what_(what) {}
  double max_command_v() const noexcept override { return 5.0; }
  bool lockstep() const noexcept override { return true; }
  std::vector<std::string> calls;

 protected:
  PlantError OnConfigure() override { return Hook("configure"); }
  PlantError OnActivate() override { return Hook("activate"); }
  PlantError OnRead(PlantReading&) override { return Hook("read"); }
  PlantError OnWrite(double) override { return Hook("write"); }
  PlantError OnDeactivate() override { return Hook("deactivate"); }

 private:
  PlantError Hook(const std::string& step) {
    calls.push_back(step);
    if (step != step_) return PlantError::kOk;
    switch (what_) {
      case What::kRuntimeError:
        throw std::runtime_error("MuJoCo: mj_stackAlloc: insufficient memory");
      case What::kBadAlloc:
        throw std::bad_alloc();
      case What::kNotAnException:
        throw 42;
    }
    return PlantError::kOk;
  }
  std::string step_;
  What what_;
};

// one lifecycle step's result and the detail text right after it
struct StepOutcome {
  PlantError error;
  std::string detail;
};

// runs the whole lifecycle; returns each step's outcome in order
std::vector<StepOutcome> RunLifecycle(Plant& plant) {
  PlantReading sample;
  std::vector<StepOutcome> out;
  const auto record = [&](PlantError e) { out.push_back({e, plant.error_detail()}); };
  record(plant.Configure());
  record(plant.Activate());
  record(plant.Read(sample));
  record(plant.Write(1.0));
  record(plant.Deactivate());
  return out;
}

TEST(Plant, AnExceptionInAnyLifecycleStepIsADeviceFaultNamingIt) {
  const std::vector<std::string> steps = {"configure", "activate", "read", "write", "deactivate"};
  for (std::size_t i = 0; i < steps.size(); ++i) {
    for (auto what : {ThrowingPlant::What::kRuntimeError, ThrowingPlant::What::kBadAlloc,
                      ThrowingPlant::What::kNotAnException}) {
      SCOPED_TRACE(steps[i] + " throws kind " + std::to_string(static_cast<int>(what)));
      ThrowingPlant plant(steps[i], what);
      const std::vector<StepOutcome> outcomes = RunLifecycle(plant);
      EXPECT_EQ(outcomes[i].error, PlantError::kDeviceFault);
      const std::string& detail = outcomes[i].detail;
      EXPECT_EQ(detail.rfind(steps[i] + ": ", 0), 0u) << detail;
      const char* expected = what == ThrowingPlant::What::kRuntimeError ? "mj_stackAlloc"
                             : what == ThrowingPlant::What::kBadAlloc   ? "bad_alloc"
                                                                        : "unknown exception";
      EXPECT_NE(detail.find(expected), std::string::npos) << detail;
      // the steps before succeeded; a failed configure or activate leaves the plant
      // where it was, so the later steps are out of order, but the safe state is still
      // reached by deactivate whenever the plant was configured
      for (std::size_t k = 0; k < i; ++k) {
        EXPECT_EQ(outcomes[k].error, PlantError::kOk) << steps[k];
      }
      if (i == 0) {
        EXPECT_EQ(plant.state(), PlantState::kUnconfigured);
      } else {
        EXPECT_EQ(plant.state(), PlantState::kInactive);
        EXPECT_EQ(plant.calls.back(), "deactivate");
      }
    }
  }
}

}  // namespace
}  // namespace pneumarm::io
