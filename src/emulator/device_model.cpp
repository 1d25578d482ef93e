#include "pneumarm/emulator/device_model.hpp"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <stdexcept>

#include "pneumarm/input_error.hpp"
#include "pneumarm/experiment/runner.hpp"

namespace pneumarm::emulator {

DeviceModel::DeviceModel(const experiment::ExperimentSpec& spec, const sim::ArmModel& model,
                         const DeviceOptions& options)
    : spec_(spec),
      options_(options),
      sim_(model, spec.sensors, spec.seed),
      watchdog_(options.watchdog_timeout_s) {
  sim_.Reset(spec.joint1.Sample(0.0).position, experiment::ServoTargetsAt(spec, 0.0));
}

DeviceModel::~DeviceModel() { StopClock(); }

void DeviceModel::StartClock(double tick_s) {
  if (!(tick_s > 0.0)) throw InputError("DeviceModel::StartClock: tick must be > 0 s");
  if (clock_.joinable()) throw std::logic_error("DeviceModel::StartClock: already started");
  clock_stop_ = false;
  clock_ = std::thread([this, tick_s] {
    using Clock = std::chrono::steady_clock;  // CLOCK_MONOTONIC, as MonotonicNow_s
    const auto tick = std::chrono::duration_cast<Clock::duration>(std::chrono::duration<double>(tick_s));
    std::unique_lock<std::mutex> lock(mutex_);
    auto next = Clock::now();
    while (!clock_stop_) {
      next += tick;
      if (clock_wake_.wait_until(lock, next, [this] { return clock_stop_; })) break;
      const auto woke = Clock::now();
      ++report_.clock_ticks;
      report_.clock_late_max_s = std::max(
          report_.clock_late_max_s, std::chrono::duration<double>(woke - next).count());
      TickLocked(MonotonicNow_s());
      // ticks missed while the thread was not scheduled are not made up
      next = std::max(next, Clock::now());
    }
  });
}

void DeviceModel::StopClock() {
  {
    std::lock_guard<std::mutex> lock(mutex_);
    clock_stop_ = true;
  }
  clock_wake_.notify_all();
  if (clock_.joinable()) clock_.join();
}

double DeviceModel::RunTime_s(double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  return RunTimeLocked_s(now_s);
}

double DeviceModel::RunTimeLocked_s(double now_s) const {
  if (!report_.run_started) return std::numeric_limits<double>::quiet_NaN();
  return options_.lockstep ? static_cast<double>(lockstep_periods_) * spec_.control_period_s
                           : now_s - start_s_;
}

double DeviceModel::WatchdogClock_s(double now_s) const {
  return options_.lockstep ? RunTimeLocked_s(now_s) : now_s;
}

void DeviceModel::AdvanceTo(double now_s) {
  if (!report_.run_started || options_.lockstep) return;
  AdvanceRunTo(now_s - start_s_);
}

void DeviceModel::AdvanceRunTo(double target_s) {
  const double period_s = spec_.control_period_s;
  const double half_step_s = 0.5 * sim_.mj_model()->opt.timestep;
  // servo targets follow their trajectories on the control period's grid, as in `run`:
  // each period's from its start, whenever the unit is called (so that the physics do
  // not depend on when the clock thread and the requests happened to advance them)
  while (sim_.time_s() < target_s - half_step_s) {
    const double period = std::floor((sim_.time_s() + half_step_s) / period_s);
    sim_.SetServoTargets(experiment::ServoTargetsAt(spec_, period * period_s));
    sim_.AdvanceTo(std::min(target_s, (period + 1.0) * period_s));
  }
}

void DeviceModel::ApplyValve() {
  const bool drive = report_.enabled && !report_.watchdog_tripped && !report_.command_fault;
  report_.applied_v = drive ? command_v_ : 0.0;
  sim_.SetValveCommand(report_.applied_v);
}

void DeviceModel::CheckWatchdog(double now_s) {
  if (!report_.enabled || report_.watchdog_tripped || watchdog_.Alive(WatchdogClock_s(now_s))) {
    return;
  }
  report_.watchdog_tripped = true;
  report_.watchdog_trip_run_s = RunTimeLocked_s(now_s);
  ApplyValve();
}

void DeviceModel::Tick(double now_s) {
  std::lock_guard<std::mutex> lock(mutex_);
  TickLocked(now_s);
}

double DeviceModel::OrderedLocked(double now_s) {
  latest_now_s_ = std::max(latest_now_s_, now_s);
  return latest_now_s_;
}

double DeviceModel::TickLocked(double now_s) {
  now_s = OrderedLocked(now_s);
  AdvanceTo(now_s);
  CheckWatchdog(now_s);
  return now_s;
}

void DeviceModel::ReadInputs(double now_s, io::InputRegisters& regs) {
  std::lock_guard<std::mutex> lock(mutex_);
  now_s = TickLocked(now_s);
  ++report_.reads;
  last_read_run_s_ = RunTimeLocked_s(now_s);
  const control::Sample m = sim_.Measure();
  const double run_s = RunTimeLocked_s(now_s);
  // hooks compare against run time, which is NaN (never reached) before the run
  if (!(run_s >= options_.freeze_heartbeat_after_s)) ++heartbeat_;
  io::SensorFrame f;
  f.piston_position_m = run_s >= options_.nan_after_s ? std::nan("") : m.piston_position_m;
  f.pressure_a_pa = m.pressure_a_pa;
  f.pressure_b_pa = m.pressure_b_pa;
  f.q3_m = m.q3_m;
  f.q4_rad = m.q4_rad;
  f.status = static_cast<std::uint16_t>((report_.enabled ? io::kStatusEnabled : 0) |
                                        (report_.watchdog_tripped ? io::kStatusWatchdogTrip : 0) |
                                        (report_.command_fault ? io::kStatusCommandFault : 0) |
                                        (options_.lockstep ? io::kStatusLockstep : 0));
  f.heartbeat = heartbeat_;
  f.valve_applied_v = report_.applied_v;
  f.map_version = options_.map_version;
  io::EncodeSensorFrame(f, regs);
}

bool DeviceModel::WriteHolding(double now_s, const io::HoldingRegisters& regs, ConnectionId from) {
  std::lock_guard<std::mutex> lock(mutex_);
  now_s = OrderedLocked(now_s);
  if (owner_ != 0 && from != owner_) {
    ++report_.refused_writes;
    return false;
  }
  const io::CommandFrame c = io::DecodeCommandFrame(regs);
  const bool run_starts = c.enable && !report_.enabled;
  if (run_starts) {
    // rising edge: a new run from the experiment's initial state
    sim_.Reset(spec_.joint1.Sample(0.0).position, experiment::ServoTargetsAt(spec_, 0.0));
    report_ = DeviceReport{};
    report_.run_started = true;
    start_s_ = now_s;
    lockstep_periods_ = 0;
    exchanges_.clear();
    last_read_run_s_ = std::numeric_limits<double>::quiet_NaN();
    watchdog_.Reset(c.heartbeat, WatchdogClock_s(now_s));
  }
  TickLocked(now_s);
  ++report_.writes;
  report_.enabled = c.enable;
  owner_ = c.enable ? from : 0;
  report_.last_command_v = c.valve_v;
  report_.last_command_run_s = RunTimeLocked_s(now_s);
  const bool safe = !c.enable || c.valve_v == 0.0;
  if (!safe) {
    report_.safe_command_run_s = std::numeric_limits<double>::quiet_NaN();
  } else if (std::isnan(report_.safe_command_run_s)) {
    report_.safe_command_run_s = report_.last_command_run_s;
  }
  if (report_.enabled) watchdog_.Update(c.heartbeat, WatchdogClock_s(now_s));
  if (report_.run_started && !run_starts) RecordExchange();
  const double limit_v = spec_.pneumatics.valve.max_command_v;
  if (std::fabs(c.valve_v) <= limit_v) {
    command_v_ = c.valve_v;
  } else {
    report_.command_fault = true;
  }
  ApplyValve();
  // in lockstep, the command acts for one control period (zero-order hold), as in `run`
  if (options_.lockstep && report_.run_started && !run_starts) {
    ++lockstep_periods_;
    AdvanceRunTo(static_cast<double>(lockstep_periods_) * spec_.control_period_s);
  }
  return true;
}

void DeviceModel::RecordExchange() {
  if (exchanges_.size() < kMaxRecordedExchanges) {
    exchanges_.push_back({last_read_run_s_, report_.last_command_run_s});
    ++report_.exchanges_recorded;
  } else {
    ++report_.exchanges_dropped;
  }
  last_read_run_s_ = std::numeric_limits<double>::quiet_NaN();
}

void DeviceModel::Disconnected(double now_s, ConnectionId who) {
  std::lock_guard<std::mutex> lock(mutex_);
  if (who == 0 || who != owner_) return;
  TickLocked(now_s);
  owner_ = 0;
  report_.enabled = false;
  ApplyValve();
}

ConnectionId DeviceModel::Owner() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return owner_;
}

DeviceReport DeviceModel::Report(double now_s) const {
  std::lock_guard<std::mutex> lock(mutex_);
  DeviceReport r = report_;
  r.run_time_s = report_.run_started ? RunTimeLocked_s(now_s) : 0.0;
  return r;
}

std::vector<ExchangeTiming> DeviceModel::Exchanges() const {
  std::lock_guard<std::mutex> lock(mutex_);
  return exchanges_;
}

}  // namespace pneumarm::emulator
