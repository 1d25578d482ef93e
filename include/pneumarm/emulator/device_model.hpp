#pragma once
// The valve/sensor I/O unit as the device emulator serves it: the MuJoCo simulation
// of an experiment behind the register map, advanced to the wall clock on every
// request and tick. Joints 2-5 follow the experiment's trajectories, as the rest of
// the robot would. The unit's own watchdog centres the valve (0 V) when the
// controller's heartbeat stops for longer than its timeout; the trip is latched until
// the controller enables the outputs again.
//
// The run starts (time 0, the simulation reset) on each rising edge of the enable bit.
// In lockstep the unit's clock is the controller's: each command write after the
// enabling one applies the command and then advances the physics one control period,
// so a run is the in-process run of the experiment whatever the scheduling delays of
// either process. Its watchdog then counts run time too: it trips when the commands
// keep coming with a frozen heartbeat, not when the controller is merely late (the
// physics wait for it).
//
// One controller owns the valve: the connection whose write enabled the outputs, until
// it disables them or its connection closes (then the outputs are disabled and the
// valve centred). Meanwhile the writes of every other connection are refused (the
// server answers them with exception 06) and counted; anyone may read.
//
// The unit's clock: StartClock runs the physics and the watchdog on a thread of their
// own at a fixed tick, so that no client (one that floods, stalls or holds up the
// server) can keep the watchdog from centring the valve. Without it, the device moves
// only when called (the tests of this class set the clock by hand).
// Test hooks freeze the sensor heartbeat or publish NaN from a given run time.

#include <atomic>
#include <condition_variable>
#include <cstdint>
#include <limits>
#include <mutex>
#include <thread>
#include <vector>

#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/emulator/modbus_server.hpp"
#include "pneumarm/io/hw/register_map.hpp"
#include "pneumarm/io/hw/watchdog.hpp"
#include "pneumarm/sim/simulation.hpp"

namespace pneumarm::emulator {

// the unit's settings and test hooks (run times [s]; infinity: never)
struct DeviceOptions {
  // longest silence of the controller's heartbeat before the valve is centred [s];
  // assumption: 200 ms, as I/O units' output watchdogs are set (tens to hundreds of
  // ms), and beyond the longest silence deploy's default limits allow (100 ms of stale
  // data, 90 ms of overruns), so that the unit trips only when the controller is gone
  double watchdog_timeout_s = 0.200;
  double freeze_heartbeat_after_s = std::numeric_limits<double>::infinity();
  double nan_after_s = std::numeric_limits<double>::infinity();  // piston position NaN
  std::uint16_t map_version = io::kRegisterMapVersion;           // what the unit claims to speak
  bool lockstep = false;  // physics clocked by the command writes instead of the wall clock
};

// what the unit saw, for the emulator's report
struct DeviceReport {
  bool run_started = false;
  double run_time_s = 0.0;  // at the report
  long reads = 0;
  long writes = 0;
  // writes refused because another connection owned the outputs
  long refused_writes = 0;
  // the last valve command written by the controller [V] (NaN if none or invalid),
  // at run time last_command_run_s
  double last_command_v = std::numeric_limits<double>::quiet_NaN();
  double last_command_run_s = std::numeric_limits<double>::quiet_NaN();
  // run time of the first safe write (0 V or outputs disabled) after the last write
  // that drove the valve; NaN while the last write drives it
  double safe_command_run_s = std::numeric_limits<double>::quiet_NaN();
  bool enabled = false;
  double applied_v = 0.0;  // what the valve gets [V]
  bool watchdog_tripped = false;
  double watchdog_trip_run_s = std::numeric_limits<double>::quiet_NaN();
  bool command_fault = false;
  // the clock thread's ticks and how late the latest was [s] (StartClock)
  long clock_ticks = 0;
  double clock_late_max_s = 0.0;
  // exchanges recorded (DeviceModel::Exchanges) and those beyond its bound, not kept
  long exchanges_recorded = 0;
  long exchanges_dropped = 0;
  // connections the server closed for their silence (idle timeout) or to make room for
  // a newcomer (filled in by the emulator from the server's ConnectionCounts)
  long connections_timed_out = 0;
  long connections_evicted = 0;
};

// one command write of the run (after the enabling one), in the unit's run time [s]:
// when the latest sensor sample was served before it, and when the command came. The
// controller means its k-th sample at k control periods; how far the unit's sample
// times stray from that grid, and how long each command takes after its sample, is
// the timing the plant really saw (a loop in real time on both sides keeps both small)
struct ExchangeTiming {
  double read_run_s = std::numeric_limits<double>::quiet_NaN();  // NaN: no read since the last write
  double write_run_s = 0.0;
};

// exchanges kept per run: 2^20, 31 min of 1.8 ms periods (16 MiB)
inline constexpr std::size_t kMaxRecordedExchanges = std::size_t{1} << 20;

class DeviceModel final : public RegisterDevice {
 public:
  // `spec` and `model` must outlive the device; throws for invalid options
  DeviceModel(const experiment::ExperimentSpec& spec, const sim::ArmModel& model,
              const DeviceOptions& options);
  // stops the clock thread, if started
  ~DeviceModel() override;
  DeviceModel(const DeviceModel&) = delete;
  DeviceModel& operator=(const DeviceModel&) = delete;

  // every call below may come from any thread (one lock)
  void ReadInputs(double now_s, io::InputRegisters& regs) override;
  // false when another connection owns the outputs (counted in refused_writes)
  bool WriteHolding(double now_s, const io::HoldingRegisters& regs, ConnectionId from) override;
  // the owner's connection gone: outputs disabled, valve centred
  void Disconnected(double now_s, ConnectionId who) override;
  void Tick(double now_s) override;
  double RunTime_s(double now_s) const override;
  ConnectionId Owner() const override;

  // ticks the device at MonotonicNow_s() every tick_s [s] from a thread of its own
  // until StopClock or destruction (call once; a thread started after EnterRealtime
  // inherits its scheduling)
  void StartClock(double tick_s);
  void StopClock();

  // what the unit saw up to now_s
  DeviceReport Report(double now_s) const;
  // the current run's exchanges, in order (the first kMaxRecordedExchanges)
  std::vector<ExchangeTiming> Exchanges() const;
  // the simulation behind the registers (not while the clock runs)
  const sim::Simulation& simulation() const noexcept { return sim_; }

 private:
  // advances to `now_s` (ordered: OrderedLocked) and checks the watchdog; the time used
  double TickLocked(double now_s);
  // `now_s`, or the latest time a call has seen if that is later (latest_now_s_)
  double OrderedLocked(double now_s);
  double RunTimeLocked_s(double now_s) const;
  // physics to the run time of now_s (wall clock only), servos following their trajectories
  void AdvanceTo(double now_s);
  // physics to run time target_s, servo targets updated every control period
  void AdvanceRunTo(double target_s);
  void ApplyValve();
  // the write in force as an exchange of the run (beside the latest read)
  void RecordExchange();
  void CheckWatchdog(double now_s);
  // the time the watchdog counts in [s]: wall clock, or run time in lockstep
  double WatchdogClock_s(double now_s) const;

  const experiment::ExperimentSpec& spec_;
  DeviceOptions options_;
  sim::Simulation sim_;
  io::HeartbeatWatchdog watchdog_;
  DeviceReport report_;
  double start_s_ = 0.0;       // wall time of the run's start
  long lockstep_periods_ = 0;  // command writes since the run's start (lockstep only)
  std::uint16_t heartbeat_ = 0;
  double command_v_ = 0.0;  // the valid command in force
  double last_read_run_s_ = std::numeric_limits<double>::quiet_NaN();  // since the last write
  // the latest time a call has seen [s]: a request's time, read before it waited for the
  // lock, may lie before a tick that advanced the physics meanwhile; it counts as this
  // time, so that the times recorded are the times the physics reflect
  double latest_now_s_ = -std::numeric_limits<double>::infinity();
  std::vector<ExchangeTiming> exchanges_;
  // the connection that enabled the outputs (0: none)
  ConnectionId owner_ = 0;

  mutable std::mutex mutex_;  // everything above
  std::condition_variable clock_wake_;
  bool clock_stop_ = false;  // under mutex_
  std::thread clock_;
};

}  // namespace pneumarm::emulator
