// the real-time loop, paced against the in-process simulation: periods on the
// absolute grid with sub-period jitter, the log preallocated and complete, and each
// loop-side safe stop (signal, soft limit, overrun streak) ending at 0 V.

#include "pneumarm/io/hw/rt_loop.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <atomic>
#include <csignal>
#include <cstdlib>
#include <new>
#include <thread>

#include "../../support/allocation_counter.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/emulator/modbus_server.hpp"
#include "pneumarm/io/hw/modbus_tcp_plant.hpp"
#include "pneumarm/sim/sim_plant.hpp"

namespace pneumarm::io {
namespace {

// the emulated unit these tests talk to (emulator/)
using emulator::DeviceModel;
using emulator::DeviceOptions;
using emulator::ModbusServer;
using emulator::ServerFaults;

const std::string kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

class RtLoopTest : public ::testing::Test {
 protected:
  RtLoopTest()
      : spec_(experiment::LoadExperiment(kExperiment)), model_(experiment::BuildArmModel(spec_)) {
    options_.period_s = spec_.control_period_s;
    options_.limits.min_position_m = 0.005;
    options_.limits.max_position_m = 0.445;
    options_.realtime = false;
  }
  RtLoopResult Run() {
    sim::SimPlant plant(model_, experiment::SimPlantConfigOf(spec_));
    EXPECT_EQ(plant.Configure(), PlantError::kOk);
    RtLoopResult r = Run(plant);
    EXPECT_EQ(plant.simulation().valve_command_v(), 0.0);
    return r;
  }
  RtLoopResult Run(Plant& plant) {
    control::ControlCycle cycle(experiment::CycleSpecOf(spec_), model_.steiner());
    RtLoopResult r = RunRtLoop(plant, cycle, options_);
    EXPECT_EQ(r.safe_state_error, PlantError::kOk);
    return r;
  }
  // the allocations of this thread during one RunRtLoop on `plant`
  long AllocationsOfOneRun(Plant& plant, double duration_s) {
    options_.duration_s = duration_s;
    control::ControlCycle cycle(experiment::CycleSpecOf(spec_), model_.steiner());
    RtLoopResult r;
    const long allocations =
        pneumarm::testing::AllocationsDuring([&] { r = RunRtLoop(plant, cycle, options_); });
    EXPECT_EQ(r.reason, SafeStopReason::kCompleted) << r.detail;
    return allocations;
  }

  experiment::ExperimentSpec spec_;
  sim::ArmModel model_;
  RtLoopOptions options_;
};

TEST_F(RtLoopTest, PacedPeriodsAreCompleteAndOnTheGrid) {
  options_.duration_s = 0.9;
  options_.limits.max_overrun_streak = 1000;
  const RtLoopResult r = Run();
  ASSERT_EQ(r.reason, SafeStopReason::kCompleted) << r.detail;
  ASSERT_EQ(r.rows.size(), 501u);
  for (std::size_t k = 0; k < r.rows.size(); ++k) {
    ASSERT_DOUBLE_EQ(r.rows[k].t_s, k * options_.period_s);
  }
  EXPECT_EQ(r.jitter.samples, 501);
  EXPECT_EQ(r.jitter.period_us, 1800.0);
  // wake-up lateness is never negative (the loop sleeps to absolute deadlines); how
  // large it is depends on the machine's load, which BM_RtLoopJitter measures: a test
  // of the loop's function does not bound it (with two busy loops beside the suite the
  // median reached 2.7 ms)
  EXPECT_GE(r.jitter.p50_us, 0.0);
  EXPECT_GE(r.jitter.max_us, r.jitter.p99_us);
  // the per-period record: one entry per row, its maximum and overruns the summary's
  ASSERT_EQ(r.timing.size(), r.rows.size());
  double max_us = 0.0;
  long overruns = 0;
  for (const PeriodTiming& p : r.timing) {
    EXPECT_GE(p.lateness_us, 0.0);
    EXPECT_GE(p.done_us, p.lateness_us);  // the work ends after the wake-up
    EXPECT_EQ(p.overran, p.done_us > r.jitter.period_us);
    max_us = std::max(max_us, p.lateness_us);
    overruns += p.overran ? 1 : 0;
  }
  EXPECT_EQ(max_us, r.jitter.max_us);
  EXPECT_EQ(overruns, r.jitter.overruns);
  EXPECT_GE(r.jitter.p99_us, r.jitter.p50_us);
}

TEST_F(RtLoopTest, SigtermStopsTheLoopWithTheLogUpToIt) {
  options_.duration_s = 10.0;
  options_.limits.max_overrun_streak = 1000;
  std::thread killer([] {
    std::this_thread::sleep_for(std::chrono::milliseconds(300));
    std::raise(SIGTERM);
  });
  const RtLoopResult r = Run();
  killer.join();
  EXPECT_EQ(r.reason, SafeStopReason::kSignal);
  EXPECT_EQ(SafeStopExitCode(r.reason), 3);
  // 0.3 s of 1.8 ms periods, give or take the scheduling of the thread
  EXPECT_NEAR(r.rows.size(), 167.0, 60.0);
  EXPECT_NEAR(r.stop_t_s, r.rows.size() * options_.period_s, 1e-9);
}

TEST_F(RtLoopTest, LeavingTheSoftLimitsStopsAtOnce) {
  options_.duration_s = 1.0;
  options_.limits.min_position_m = 0.14;  // the run starts at 0.13 m
  const RtLoopResult r = Run();
  EXPECT_EQ(r.reason, SafeStopReason::kSoftLimit);
  EXPECT_TRUE(r.rows.empty());
  EXPECT_NE(r.detail.find("soft limits"), std::string::npos) << r.detail;
}

TEST_F(RtLoopTest, AStreakOfOverrunsStops) {
  // a period far shorter than one cycle's work: every period overruns
  options_.period_s = 1e-6;
  options_.duration_s = 2e-3;
  options_.limits.max_overrun_streak = 5;
  const RtLoopResult r = Run();
  EXPECT_EQ(r.reason, SafeStopReason::kOverruns);
  EXPECT_EQ(r.rows.size(), 5u);
  EXPECT_EQ(r.jitter.overruns, 5);
}

TEST_F(RtLoopTest, ThePeriodsAllocateNothing) {
  // the same allocations (before and after the loop) for 11 periods and for 1001
  options_.paced = false;
  sim::SimPlant plant(model_, experiment::SimPlantConfigOf(spec_));
  ASSERT_EQ(plant.Configure(), PlantError::kOk);
  const long few = AllocationsOfOneRun(plant, 0.018);
  const long many = AllocationsOfOneRun(plant, 1.8);
  EXPECT_EQ(many, few);
  EXPECT_GT(few, 0);  // the counter works: the log and the statistics are allocated
}

TEST_F(RtLoopTest, ThePeriodsAllocateNothingOverModbus) {
  // the emulated unit served from its own thread, whose allocations are not counted
  DeviceOptions device_options;
  device_options.watchdog_timeout_s = 10.0;
  DeviceModel device(spec_, model_, device_options);
  ModbusServer server("127.0.0.1", 0, device, ServerFaults{}, spec_.control_period_s);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.Serve([&] { return stop.load(); }); });
  ModbusTcpOptions o;
  o.port = server.port();
  o.response_timeout_s = 1.0;
  ModbusTcpPlant plant(o);
  ASSERT_EQ(plant.Configure(), PlantError::kOk) << plant.error_detail();
  options_.limits.max_overrun_streak = 1000;
  const long few = AllocationsOfOneRun(plant, 0.018);
  const long many = AllocationsOfOneRun(plant, 0.36);
  stop = true;
  serving.join();
  EXPECT_EQ(many, few);
}

}  // namespace
}  // namespace pneumarm::io
