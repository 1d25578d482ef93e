// the emulated I/O unit in process, on a clock the test sets: the run starts on the
// enable edge, physics follows the wall clock, the watchdog centres the valve exactly
// after its timeout and latches, invalid commands are refused, the hooks fire, and the
// connection that enabled the outputs owns them. On its own clock thread, the watchdog
// trips with nobody calling the unit. In
// lockstep the physics advance one period per command write, and a loop through the
// registers is the in-process run up to the registers' resolution.

#include "pneumarm/emulator/device_model.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <thread>
#include <vector>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "register_loop.hpp"

namespace pneumarm::emulator {
namespace {

// the register map and hardware-side names used here (io/hw)
using io::DecodeSensorFrame;
using io::EncodeCommandFrame;
using io::HoldingRegisters;
using io::InputRegisters;
using io::SensorFrame;
using io::kStatusCommandFault;
using io::kStatusEnabled;
using io::kStatusLockstep;
using io::kStatusSensorFault;
using io::kStatusWatchdogTrip;

const std::string kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";
// the connection the controller's writes come from
constexpr ConnectionId kController = 1;

class DeviceModelTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    spec_ = new experiment::ExperimentSpec(experiment::LoadExperiment(kExperiment));
    model_ = new sim::ArmModel(experiment::BuildArmModel(*spec_));
  }
  static void TearDownTestSuite() {
    delete model_;
    delete spec_;
  }

  static HoldingRegisters Command(double valve_v, std::uint16_t heartbeat, bool enable) {
    HoldingRegisters regs{};
    EncodeCommandFrame({valve_v, heartbeat, enable}, regs);
    return regs;
  }
  static SensorFrame Read(DeviceModel& d, double now_s) {
    InputRegisters regs{};
    d.ReadInputs(now_s, regs);
    return DecodeSensorFrame(regs);
  }

  static experiment::ExperimentSpec* spec_;
  static sim::ArmModel* model_;
};

experiment::ExperimentSpec* DeviceModelTest::spec_ = nullptr;
sim::ArmModel* DeviceModelTest::model_ = nullptr;

TEST_F(DeviceModelTest, TheRunStartsOnTheEnableEdgeAndFollowsTheClock) {
  DeviceOptions options;
  options.watchdog_timeout_s = 1.0;
  DeviceModel d(*spec_, *model_, options);
  EXPECT_TRUE(std::isnan(d.RunTime_s(100.0)));
  d.Tick(100.5);
  EXPECT_EQ(d.simulation().time_s(), 0.0);  // nothing moves before the run
  d.WriteHolding(101.0, Command(0.0, 1, true), kController);
  EXPECT_DOUBLE_EQ(d.RunTime_s(101.25), 0.25);
  const SensorFrame f = Read(d, 101.25);
  EXPECT_NEAR(d.simulation().time_s(), 0.25, 0.5 * spec_->physics_timestep_s);
  EXPECT_EQ(f.status, kStatusEnabled);
  EXPECT_NEAR(f.piston_position_m, 0.13, 1e-3);
}

TEST_F(DeviceModelTest, TheWatchdogCentresTheValveAfterItsTimeoutAndLatches) {
  DeviceOptions options;
  options.watchdog_timeout_s = 0.050;
  DeviceModel d(*spec_, *model_, options);
  d.WriteHolding(0.0, Command(0.0, 1, true), kController);
  std::uint16_t hb = 1;
  for (int k = 1; k <= 100; ++k) d.WriteHolding(k * 0.0018, Command(2.0, ++hb, true), kController);
  const double last_s = 100 * 0.0018;
  EXPECT_DOUBLE_EQ(d.Report(last_s).applied_v, 2.0);
  d.Tick(last_s + 0.0499);
  EXPECT_DOUBLE_EQ(d.Report(last_s + 0.0499).applied_v, 2.0);
  d.Tick(last_s + 0.0501);
  const DeviceReport r = d.Report(last_s + 0.0501);
  EXPECT_TRUE(r.watchdog_tripped);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_EQ(d.simulation().valve_command_v(), 0.0);
  EXPECT_NEAR(r.watchdog_trip_run_s, last_s + 0.0501, 1e-12);
  EXPECT_TRUE(Read(d, last_s + 0.06).status & kStatusWatchdogTrip);
  // latched: a late heartbeat does not reopen the valve, a new enable edge does
  d.WriteHolding(last_s + 0.07, Command(2.0, ++hb, true), kController);
  EXPECT_EQ(d.Report(last_s + 0.07).applied_v, 0.0);
  d.WriteHolding(last_s + 0.08, Command(0.0, ++hb, false), kController);
  d.WriteHolding(last_s + 0.09, Command(1.0, ++hb, true), kController);
  EXPECT_EQ(d.Report(last_s + 0.09).applied_v, 1.0);
  EXPECT_FALSE(d.Report(last_s + 0.09).watchdog_tripped);
}

TEST_F(DeviceModelTest, InvalidOrOutOfRangeCommandsCentreTheValve) {
  DeviceModel d(*spec_, *model_, DeviceOptions{});
  d.WriteHolding(0.0, Command(0.0, 1, true), kController);
  d.WriteHolding(0.001, Command(1.0, 2, true), kController);
  EXPECT_EQ(d.Report(0.001).applied_v, 1.0);
  d.WriteHolding(0.002, Command(5.5, 3, true), kController);  // beyond the valve's 5 V
  DeviceReport r = d.Report(0.002);
  EXPECT_TRUE(r.command_fault);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_DOUBLE_EQ(r.last_command_v, 5.5);
  EXPECT_TRUE(Read(d, 0.003).status & kStatusCommandFault);
  DeviceModel e(*spec_, *model_, DeviceOptions{});
  e.WriteHolding(0.0, Command(0.0, 1, true), kController);
  e.WriteHolding(0.001, Command(std::nan(""), 2, true), kController);  // the invalid code
  EXPECT_TRUE(e.Report(0.001).command_fault);
  EXPECT_EQ(e.Report(0.001).applied_v, 0.0);
}

TEST_F(DeviceModelTest, DisablingCentresTheValve) {
  DeviceModel d(*spec_, *model_, DeviceOptions{});
  d.WriteHolding(0.0, Command(3.0, 1, true), kController);
  EXPECT_EQ(d.Report(0.0).applied_v, 3.0);
  EXPECT_TRUE(std::isnan(d.Report(0.0).safe_command_run_s));
  d.WriteHolding(0.001, Command(3.0, 2, false), kController);
  EXPECT_EQ(d.Report(0.001).applied_v, 0.0);
  // the first safe write is remembered, later ones do not move it
  d.WriteHolding(0.002, Command(0.0, 3, false), kController);
  EXPECT_DOUBLE_EQ(d.Report(0.002).safe_command_run_s, 0.001);
  EXPECT_EQ(d.simulation().valve_command_v(), 0.0);
}

TEST_F(DeviceModelTest, TheConnectionThatEnabledTheOutputsOwnsThemUntilItLetsGo) {
  constexpr ConnectionId kOther = 2;
  DeviceOptions options;
  options.watchdog_timeout_s = 10.0;
  DeviceModel d(*spec_, *model_, options);
  // before anyone enables the outputs, anyone may write the safe command
  EXPECT_TRUE(d.WriteHolding(0.0, Command(0.0, 1, false), kOther));
  EXPECT_TRUE(d.WriteHolding(0.001, Command(1.0, 1, true), kController));
  // while the controller owns them, another connection's writes are refused and
  // counted, the valve keeps the owner's command
  EXPECT_FALSE(d.WriteHolding(0.002, Command(2.0, 5, true), kOther));
  EXPECT_FALSE(d.WriteHolding(0.003, Command(0.0, 6, false), kOther));
  DeviceReport r = d.Report(0.003);
  EXPECT_EQ(r.refused_writes, 2);
  EXPECT_EQ(r.writes, 1);  // the enabling one (the run's report starts at its edge)
  EXPECT_EQ(r.applied_v, 1.0);
  EXPECT_TRUE(r.enabled);
  // another connection closing changes nothing
  d.Disconnected(0.004, kOther);
  EXPECT_EQ(d.Report(0.004).applied_v, 1.0);
  // the owner disables: the outputs are free for the next one
  EXPECT_TRUE(d.WriteHolding(0.005, Command(0.0, 2, false), kController));
  EXPECT_TRUE(d.WriteHolding(0.006, Command(1.5, 7, true), kOther));
  EXPECT_FALSE(d.WriteHolding(0.007, Command(0.0, 3, true), kController));
  EXPECT_EQ(d.Report(0.007).applied_v, 1.5);
  // the owner's connection drops: outputs disabled, valve centred, free again
  d.Disconnected(0.008, kOther);
  r = d.Report(0.008);
  EXPECT_FALSE(r.enabled);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_EQ(d.simulation().valve_command_v(), 0.0);
  EXPECT_TRUE(d.WriteHolding(0.009, Command(0.5, 4, true), kController));
  EXPECT_EQ(d.Report(0.009).applied_v, 0.5);
}

TEST_F(DeviceModelTest, OnItsOwnClockTheWatchdogTripsWithNobodyCallingIt) {
  // the unit as a stalled server leaves it: enabled at 2 V, then no call at all
  DeviceOptions options;
  options.watchdog_timeout_s = 0.050;
  DeviceModel d(*spec_, *model_, options);
  d.StartClock(spec_->control_period_s);
  d.WriteHolding(MonotonicNow_s(), Command(2.0, 1, true), kController);
  // a condition with a generous deadline, not a time: the clock thread trips it
  const double deadline_s = MonotonicNow_s() + 10.0;
  while (!d.Report(MonotonicNow_s()).watchdog_tripped && MonotonicNow_s() < deadline_s) {
    std::this_thread::sleep_for(std::chrono::milliseconds(5));
  }
  d.StopClock();
  const DeviceReport r = d.Report(MonotonicNow_s());
  ASSERT_TRUE(r.watchdog_tripped);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_EQ(d.simulation().valve_command_v(), 0.0);
  EXPECT_GE(r.watchdog_trip_run_s, options.watchdog_timeout_s);
  // and the physics moved with it: the simulation reached the trip's run time
  EXPECT_GE(d.simulation().time_s(), r.watchdog_trip_run_s - spec_->control_period_s);
}

TEST_F(DeviceModelTest, EachCommandWriteIsRecordedWithTheSampleBeforeItInRunTime) {
  DeviceModel d(*spec_, *model_, DeviceOptions{});
  d.WriteHolding(10.0, Command(0.0, 1, true), kController);  // the run starts: no exchange
  EXPECT_TRUE(d.Exchanges().empty());
  Read(d, 10.0018);
  Read(d, 10.0020);  // the latest sample before the write is the one that counts
  d.WriteHolding(10.0023, Command(0.1, 2, true), kController);
  d.WriteHolding(10.0041, Command(0.2, 3, true), kController);  // no read before it
  std::vector<ExchangeTiming> e = d.Exchanges();
  ASSERT_EQ(e.size(), 2u);
  EXPECT_NEAR(e[0].read_run_s, 0.0020, 1e-9);
  EXPECT_NEAR(e[0].write_run_s, 0.0023, 1e-9);
  EXPECT_TRUE(std::isnan(e[1].read_run_s));
  EXPECT_NEAR(e[1].write_run_s, 0.0041, 1e-9);
  EXPECT_EQ(d.Report(10.005).exchanges_recorded, 2);
  // a new run starts a new record; a refused write is no exchange
  d.WriteHolding(10.006, Command(0.0, 4, false), kController);
  d.WriteHolding(10.010, Command(0.0, 5, true), kController);
  EXPECT_FALSE(d.WriteHolding(10.011, Command(1.0, 6, true), kController + 1));
  Read(d, 10.012);
  d.WriteHolding(10.013, Command(0.3, 6, true), kController);
  e = d.Exchanges();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].read_run_s, 0.002, 1e-9);
  EXPECT_NEAR(e[0].write_run_s, 0.003, 1e-9);
}

TEST_F(DeviceModelTest, ARequestThatWaitedBehindATickCountsAtTheTicksTime) {
  // the clock thread ticked at 10.0030 s (a physics step past 2.7 ms of run time) while a
  // read stamped 10.0026 s waited for the lock: the read serves the state after that
  // step, so it is recorded at the tick's time, the time its state is from (a replay of
  // the record then serves the same state)
  DeviceModel d(*spec_, *model_, DeviceOptions{});
  d.WriteHolding(10.0, Command(0.0, 1, true), kController);
  d.Tick(10.0030);
  Read(d, 10.0026);
  d.WriteHolding(10.0027, Command(0.1, 2, true), kController);
  const std::vector<ExchangeTiming> e = d.Exchanges();
  ASSERT_EQ(e.size(), 1u);
  EXPECT_NEAR(e[0].read_run_s, 0.0030, 1e-9);
  EXPECT_NEAR(e[0].write_run_s, 0.0030, 1e-9);
}

TEST_F(DeviceModelTest, ThePhysicsDependOnWhenSamplesAndCommandsCameNotOnTheTicks) {
  // two units fed the same exchanges at uneven times into the first move (joint 3's
  // servo moving from 10 s); one is also ticked in between, as its clock thread does at
  // whatever phase: the same readings, bit for bit. And a second run (disable, enable)
  // repeats the first, noise included
  const auto run = [&](DeviceModel& d, bool ticks, double start_s) {
    std::vector<SensorFrame> frames;
    d.WriteHolding(start_s, Command(0.0, 1, true), kController);
    std::uint16_t hb = 1;
    for (int k = 0; k < 6200; ++k) {
      const double t_s = start_s + k * spec_->control_period_s + 1e-4 * (k % 7);
      if (ticks) d.Tick(t_s - 0.00077);
      frames.push_back(Read(d, t_s));
      if (ticks) d.Tick(t_s + 0.0001);
      d.WriteHolding(t_s + 0.0002 + 1e-5 * (k % 3), Command(k % 50 < 25 ? 1.0 : -1.0, ++hb, true),
                     kController);
    }
    d.WriteHolding(start_s + 12.0, Command(0.0, ++hb, false), kController);
    return frames;
  };
  DeviceOptions options;
  options.watchdog_timeout_s = 10.0;
  DeviceModel plain(*spec_, *model_, options), ticked(*spec_, *model_, options);
  const std::vector<SensorFrame> a = run(plain, false, 0.0);
  const std::vector<SensorFrame> b = run(ticked, true, 0.0);
  const std::vector<SensorFrame> again = run(ticked, true, 20.0);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_GT(std::fabs(a.back().q3_m - a.front().q3_m), 1e-3);  // joint 3 moved
  for (std::size_t k = 0; k < a.size(); ++k) {
    ASSERT_EQ(a[k].piston_position_m, b[k].piston_position_m) << "sample " << k;
    ASSERT_EQ(a[k].pressure_a_pa, b[k].pressure_a_pa) << "sample " << k;
    ASSERT_EQ(a[k].q3_m, b[k].q3_m) << "sample " << k;
    ASSERT_EQ(a[k].piston_position_m, again[k].piston_position_m) << "sample " << k;
    ASSERT_EQ(a[k].pressure_b_pa, again[k].pressure_b_pa) << "sample " << k;
  }
}

TEST_F(DeviceModelTest, HooksFreezeTheHeartbeatAndPublishNan) {
  DeviceOptions options;
  options.freeze_heartbeat_after_s = 0.1;
  options.nan_after_s = 0.2;
  options.watchdog_timeout_s = 10.0;
  DeviceModel d(*spec_, *model_, options);
  d.WriteHolding(0.0, Command(0.0, 1, true), kController);
  const SensorFrame a = Read(d, 0.05);
  const SensorFrame b = Read(d, 0.09);
  EXPECT_NE(a.heartbeat, b.heartbeat);
  const SensorFrame c = Read(d, 0.11);
  const SensorFrame e = Read(d, 0.15);
  EXPECT_EQ(c.heartbeat, e.heartbeat);
  EXPECT_FALSE(std::isnan(e.piston_position_m));
  const SensorFrame f = Read(d, 0.21);
  EXPECT_TRUE(std::isnan(f.piston_position_m));
  EXPECT_TRUE(f.status & kStatusSensorFault);
  EXPECT_FALSE(std::isnan(f.pressure_a_pa));
}

TEST_F(DeviceModelTest, InLockstepEachCommandWriteAdvancesOnePeriodAndNothingElse) {
  DeviceOptions options;
  options.lockstep = true;
  options.watchdog_timeout_s = 10.0;
  DeviceModel d(*spec_, *model_, options);
  const double period_s = spec_->control_period_s;
  EXPECT_TRUE(Read(d, 100.0).status & kStatusLockstep);  // known before the run
  d.WriteHolding(100.0, Command(0.0, 1, true), kController);          // the run starts: time 0
  // neither the wall clock, nor reads, nor ticks move the physics
  d.Tick(105.0);
  const SensorFrame f = Read(d, 110.0);
  EXPECT_EQ(d.simulation().time_s(), 0.0);
  EXPECT_EQ(d.RunTime_s(110.0), 0.0);
  EXPECT_EQ(f.status, kStatusEnabled | kStatusLockstep);
  std::uint16_t hb = 1;
  for (int k = 1; k <= 10; ++k) {
    d.WriteHolding(110.0, Command(1.0, ++hb, true), kController);
    EXPECT_DOUBLE_EQ(d.RunTime_s(110.0), k * period_s);
    EXPECT_NEAR(d.simulation().time_s(), k * period_s, 0.5 * spec_->physics_timestep_s);
  }
  // a new enable edge restarts the run at time 0
  d.WriteHolding(110.0, Command(0.0, ++hb, false), kController);
  d.WriteHolding(110.0, Command(0.0, ++hb, true), kController);
  EXPECT_EQ(d.RunTime_s(110.0), 0.0);
  EXPECT_EQ(d.simulation().time_s(), 0.0);
}

TEST_F(DeviceModelTest, InLockstepTheWatchdogCountsRunTime) {
  DeviceOptions options;
  options.lockstep = true;
  options.watchdog_timeout_s = 0.050;
  DeviceModel d(*spec_, *model_, options);
  std::uint16_t hb = 1;
  d.WriteHolding(0.0, Command(0.0, hb, true), kController);
  // a controller 10 s late between two commands: the physics waited, so does the unit
  d.WriteHolding(10.0, Command(1.0, ++hb, true), kController);
  d.Tick(20.0);
  EXPECT_FALSE(d.Report(20.0).watchdog_tripped);
  EXPECT_DOUBLE_EQ(d.Report(20.0).applied_v, 1.0);
  // commands with a frozen heartbeat (its last change at run time 0): the trip comes
  // at the first write more than 50 ms of run time later, the 28th (28 x 1.8 ms =
  // 50.4 ms)
  const double period_s = spec_->control_period_s;
  int writes = 0;
  while (!d.Report(20.0).watchdog_tripped && writes < 100) {
    d.WriteHolding(20.0, Command(1.0, hb, true), kController);
    ++writes;
  }
  EXPECT_EQ(writes, 28);
  const DeviceReport r = d.Report(20.0);
  EXPECT_EQ(r.applied_v, 0.0);
  EXPECT_NEAR(r.watchdog_trip_run_s, 28 * period_s, 1e-12);
}

TEST_F(DeviceModelTest, InLockstepALoopThroughTheRegistersIsTheInProcessRun) {
  // the first move of the variable-mass run (joints 1 and 3 at 10-13 s)
  experiment::ExperimentSpec spec = *spec_;
  spec.duration_s = 14.0;
  const std::vector<io::LogRow> reference = experiment::RunExperiment(spec, *model_);

  DeviceOptions options;
  options.lockstep = true;
  options.watchdog_timeout_s = 10.0;
  DeviceModel d(spec, *model_, options);
  control::ControlCycle cycle(experiment::CycleSpecOf(spec), model_->steiner());
  d.WriteHolding(0.0, Command(0.0, 1, true), kController);
  // lockstep: the unit's clock is its command writes
  const std::vector<io::LogRow> rows =
      LoopThroughTheRegisters(d, cycle, reference.size(), spec.control_period_s, kController, 1,
                              [](std::size_t) { return 0.0; }, [](std::size_t) { return 0.0; });
  double max_dy_m = 0.0;
  for (std::size_t k = 0; k < rows.size(); ++k) {
    max_dy_m = std::max(max_dy_m, std::fabs(rows[k].y_m - reference[k].y_m));
  }
  // identical until the registers' rounding shows: the valve command to 1 mV, q3 and q4
  // to 1 um and 1 urad, the position decoded as counts * 1 um (one ulp away from the
  // sensor's multiple of 5 um). Stick-slip then amplifies those differences into the
  // position: measured 120 um at most, against a 3 mm tracking error
  EXPECT_EQ(rows[1].u_v, reference[1].u_v);
  EXPECT_LT(max_dy_m, 0.3e-3);
  const experiment::RunMetrics a = experiment::ComputeMetrics(rows, spec.joint1);
  const experiment::RunMetrics b = experiment::ComputeMetrics(reference, spec.joint1);
  EXPECT_EQ(a.moves_used, 1u);
  EXPECT_NEAR(a.tracking_max_mm, b.tracking_max_mm, 0.03 * b.tracking_max_mm);
  EXPECT_NEAR(a.tracking_avg_mm, b.tracking_avg_mm, 0.03 * b.tracking_avg_mm);
  // the plateaus' residual is where stick-slip decides (docs/sensitivity.md: the seed
  // alone moves it by up to about 45 %); measured 16 % apart here
  EXPECT_NEAR(a.steady_state_avg_mm, b.steady_state_avg_mm, 0.3 * b.steady_state_avg_mm);
  std::printf(
      "max |y - y_in_process| %.1f um; tracking max %.4f / %.4f mm, steady-state "
      "mean %.4f / %.4f mm\n",
      max_dy_m * 1e6, a.tracking_max_mm, b.tracking_max_mm, a.steady_state_avg_mm,
      b.steady_state_avg_mm);
}

}  // namespace
}  // namespace pneumarm::emulator
