#pragma once
// The emulated I/O unit (DeviceModel on the variable-mass experiment) served by a
// ModbusServer from a thread of the test process on a free loopback port, until
// destroyed; the unit's physics and watchdog on their own clock thread, as in
// `pneumarm emulate`.

#include <atomic>
#include <string>
#include <thread>

#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/emulator/modbus_server.hpp"

namespace pneumarm::emulator {

inline const std::string kUnitExperiment =
    PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

// the emulated unit served from a thread until destroyed
class Unit {
 public:
  Unit(const DeviceOptions& device, const ServerFaults& faults,
       const ConnectionLimits& limits = {})
      : spec_(experiment::LoadExperiment(kUnitExperiment)),
        model_(experiment::BuildArmModel(spec_)),
        device_(spec_, model_, device),
        server_("127.0.0.1", 0, device_, faults, spec_.control_period_s, limits),
        thread_([this] { server_.Serve([this] { return stop_.load(); }); }) {
    device_.StartClock(spec_.control_period_s);
  }
  ~Unit() { Stop(); }

  int port() const { return server_.port(); }
  // stops serving; afterwards the device may be inspected
  void Stop() {
    stop_ = true;
    if (thread_.joinable()) thread_.join();
    device_.StopClock();
  }
  DeviceReport Report() const { return device_.Report(MonotonicNow_s()); }
  ConnectionCounts connections() const { return server_.counts(); }

 private:
  experiment::ExperimentSpec spec_;
  sim::ArmModel model_;
  DeviceModel device_;
  ModbusServer server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

}  // namespace pneumarm::emulator
