#pragma once
// The robot as the real-time loop sees it: a hardware component with the ros2_control
// lifecycle (configure -> activate -> read/write every period -> deactivate). In the
// loop nothing throws: every call returns a PlantError. A hook that throws (MuJoCo's
// error in a simulation, an allocation failure) is a kDeviceFault whose detail names
// the step and the exception's message. Deactivate() puts the valve in its safe state
// (0 V centres the 5/3 valve) and is attempted even after a fault.

#include <array>
#include <cstdint>
#include <exception>

#include "pneumarm/control/sample.hpp"

namespace pneumarm::io {

// what a plant call can report
enum class PlantError {
  kOk,
  kConnectFailed,       // the unit could not be reached
  kConnectionLost,      // the link closed or failed mid-run
  kTimeout,             // no reply within the response timeout
  kProtocol,            // a malformed or unexpected reply
  kMapVersionMismatch,  // the unit speaks another register map
  kCommandRejected,     // NaN or outside the valve's range: not sent
  kWrongState,          // called outside the lifecycle order
  kDeviceFault,         // the unit reports a fault in its status word
};

// a short description of an error ("read timeout", ...)
const char* PlantErrorMessage(PlantError error) noexcept;

// where a plant is in its lifecycle
enum class PlantState { kUnconfigured, kInactive, kActive };

// one read of the plant: the sample the control cycle takes, and the health of the
// link it came over (the safety monitor watches both)
struct PlantReading {
  control::Sample sample;       // t_s is the loop's; the plant fills the rest
  std::uint16_t heartbeat = 0;  // changes with every fresh sample
  std::uint16_t status = 0;     // the unit's status word (register_map.hpp)
};


// a plant: the lifecycle is enforced here, the transport in the On* hooks
class Plant {
 public:
  Plant() = default;
  virtual ~Plant() = default;
  Plant(const Plant&) = delete;
  Plant& operator=(const Plant&) = delete;

  // unconfigured -> inactive: connect, check the unit (map version)
  PlantError Configure() noexcept;
  // inactive -> active: the run starts (time 0), valve centred and enabled
  PlantError Activate() noexcept;
  // the latest sample (active only); in simulation each read advances one period
  PlantError Read(PlantReading& reading) noexcept;
  // the valve command for this period [V] (active only)
  PlantError Write(double valve_v) noexcept;
  // active -> inactive: valve 0 V and outputs disabled; attempted in any state after
  // Configure(), also after a fault (a lost link is reopened once for it)
  PlantError Deactivate() noexcept;

  PlantState state() const noexcept { return state_; }
  // details of the last error (e.g. the transport's message); empty if none
  const char* error_detail() const noexcept { return detail_.data(); }
  // rethrows the exception a hook threw, kept when it became kDeviceFault (a caller
  // outside the loop may want it: `run` reports a diverging simulation as bad input);
  // does nothing if none was thrown
  void RethrowFailure() const;
  // the valve's command range [V]: |valve_v| above it is rejected
  virtual double max_command_v() const noexcept = 0;
  // true when the plant's time advances one control period per period of the loop, not
  // with the wall clock (a simulation: in process, or an emulator in lockstep, known
  // after Configure()); only such a plant may be run unpaced
  virtual bool lockstep() const noexcept = 0;

 protected:
  // the transport; each may throw, the lifecycle call above catches it
  virtual PlantError OnConfigure() = 0;
  virtual PlantError OnActivate() = 0;
  virtual PlantError OnRead(PlantReading& reading) = 0;
  virtual PlantError OnWrite(double valve_v) = 0;
  virtual PlantError OnDeactivate() = 0;

  // records the detail text of an error (printf-style, truncated) and returns it
  PlantError Fail(PlantError error, const char* format, ...) noexcept
      __attribute__((format(printf, 3, 4)));

 private:
  // calls a hook, turning what it throws into kDeviceFault named after `step`
  template <typename Hook>
  PlantError Guarded(const char* step, Hook&& hook) noexcept;

  PlantState state_ = PlantState::kUnconfigured;
  std::array<char, 256> detail_{};
  std::exception_ptr failure_;
};

}  // namespace pneumarm::io
