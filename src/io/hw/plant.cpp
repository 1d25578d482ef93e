#include "pneumarm/io/hw/plant.hpp"

#include <cmath>
#include <cstdarg>
#include <cstdio>
#include <exception>

namespace pneumarm::io {

const char* PlantErrorMessage(PlantError error) noexcept {
  switch (error) {
    case PlantError::kOk:
      return "ok";
    case PlantError::kConnectFailed:
      return "cannot connect to the I/O unit";
    case PlantError::kConnectionLost:
      return "connection to the I/O unit lost";
    case PlantError::kTimeout:
      return "no reply from the I/O unit within the timeout";
    case PlantError::kProtocol:
      return "malformed reply from the I/O unit";
    case PlantError::kMapVersionMismatch:
      return "register map version mismatch";
    case PlantError::kCommandRejected:
      return "valve command NaN or out of range";
    case PlantError::kWrongState:
      return "plant call out of lifecycle order";
    case PlantError::kDeviceFault:
      return "the I/O unit reports a fault";
  }
  return "unknown plant error";
}

template <typename Hook>
PlantError Plant::Guarded(const char* step, Hook&& hook) noexcept {
  try {
    return hook();
  } catch (const std::exception& e) {
    failure_ = std::current_exception();
    return Fail(PlantError::kDeviceFault, "%s: %s", step, e.what());
  } catch (...) {
    failure_ = std::current_exception();
    return Fail(PlantError::kDeviceFault, "%s: unknown exception", step);
  }
}

void Plant::RethrowFailure() const {
  if (failure_) std::rethrow_exception(failure_);
}

PlantError Plant::Configure() noexcept {
  if (state_ != PlantState::kUnconfigured) {
    return Fail(PlantError::kWrongState, "configure: already configured");
  }
  detail_[0] = '\0';
  const PlantError e = Guarded("configure", [&] { return OnConfigure(); });
  if (e == PlantError::kOk) state_ = PlantState::kInactive;
  return e;
}

PlantError Plant::Activate() noexcept {
  if (state_ != PlantState::kInactive) {
    return Fail(PlantError::kWrongState, "activate: plant is not configured and inactive");
  }
  const PlantError e = Guarded("activate", [&] { return OnActivate(); });
  if (e == PlantError::kOk) state_ = PlantState::kActive;
  return e;
}

PlantError Plant::Read(PlantReading& reading) noexcept {
  if (state_ != PlantState::kActive) return Fail(PlantError::kWrongState, "read: not active");
  return Guarded("read", [&] { return OnRead(reading); });
}

PlantError Plant::Write(double valve_v) noexcept {
  if (state_ != PlantState::kActive) return Fail(PlantError::kWrongState, "write: not active");
  if (!(std::fabs(valve_v) <= max_command_v())) {
    return Fail(PlantError::kCommandRejected, "valve command %g V outside +-%g V", valve_v,
                max_command_v());
  }
  return Guarded("write", [&] { return OnWrite(valve_v); });
}

PlantError Plant::Deactivate() noexcept {
  if (state_ == PlantState::kUnconfigured) {
    return Fail(PlantError::kWrongState, "deactivate: never configured");
  }
  state_ = PlantState::kInactive;
  return Guarded("deactivate", [&] { return OnDeactivate(); });
}

PlantError Plant::Fail(PlantError error, const char* format, ...) noexcept {
  va_list args;
  va_start(args, format);
  std::vsnprintf(detail_.data(), detail_.size(), format, args);
  va_end(args);
  return error;
}

}  // namespace pneumarm::io
