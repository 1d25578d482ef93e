#include "pneumarm/io/hw/modbus_tcp_plant.hpp"


#include <modbus.h>
#include <netdb.h>
#include <sys/socket.h>

#include <cerrno>
#include <cmath>
#include <stdexcept>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::io {
namespace {

// splits seconds into libmodbus's (s, us)
void SetTimeout(modbus_t* ctx, double timeout_s) {
  const auto total_us = static_cast<long>(std::llround(timeout_s * 1e6));
  const auto sec = static_cast<std::uint32_t>(total_us / 1000000);
  const auto usec = static_cast<std::uint32_t>(total_us % 1000000);
  modbus_set_response_timeout(ctx, sec, usec);
  // a byte may not be followed by silence longer than this within one reply
  modbus_set_byte_timeout(ctx, sec, usec);
}

// why `host` does not resolve for `port` (getaddrinfo's reason), empty when it does.
// libmodbus reports a name that does not resolve as ECONNREFUSED, "Connection refused"
std::string ResolutionFailure(const std::string& host, const std::string& port) noexcept {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  addrinfo* found = nullptr;
  const int rc = getaddrinfo(host.c_str(), port.c_str(), &hints, &found);
  if (rc == 0) {
    freeaddrinfo(found);
    return "";
  }
  return gai_strerror(rc);
}

}  // namespace

ModbusTcpPlant::ModbusTcpPlant(const ModbusTcpOptions& options) : options_(options) {
  if (!(options.response_timeout_s > 0.0 && options.response_timeout_s < 60.0)) {
    throw InputError("modbus-tcp plant: the response timeout must be in (0, 60) s");
  }
  if (!(options.max_command_v > 0.0)) {
    throw InputError("modbus-tcp plant: the valve range must be > 0 V");
  }
}

ModbusTcpPlant::~ModbusTcpPlant() {
  if (state() == PlantState::kActive) Deactivate();
  Disconnect();
}

PlantError ModbusTcpPlant::Connect() noexcept {
  Disconnect();
  const std::string port = std::to_string(options_.port);
  ctx_ = modbus_new_tcp_pi(options_.host.c_str(), port.c_str());
  if (ctx_ == nullptr) {
    return Fail(PlantError::kConnectFailed, "modbus-tcp://%s:%d: %s", options_.host.c_str(),
                options_.port, modbus_strerror(errno));
  }
  SetTimeout(ctx_, options_.response_timeout_s);
  if (modbus_connect(ctx_) != 0) {
    const int err = errno;
    Disconnect();
    if (err == ECONNREFUSED) {
      const std::string unresolved = ResolutionFailure(options_.host, port);
      if (!unresolved.empty()) {
        return Fail(PlantError::kConnectFailed,
                    "modbus-tcp://%s:%d: the host '%s' does not resolve to an address (%s); "
                    "check the name, or give the unit's IP address",
                    options_.host.c_str(), options_.port, options_.host.c_str(),
                    unresolved.c_str());
      }
    }
    return Fail(PlantError::kConnectFailed, "modbus-tcp://%s:%d: %s", options_.host.c_str(),
                options_.port, modbus_strerror(err));
  }
  link_ok_ = true;
  return PlantError::kOk;
}

void ModbusTcpPlant::Disconnect() noexcept {
  if (ctx_ != nullptr) {
    modbus_close(ctx_);
    modbus_free(ctx_);
    ctx_ = nullptr;
  }
  link_ok_ = false;
}

PlantError ModbusTcpPlant::TransportError(const char* what) noexcept {
  const int err = errno;
  PlantError kind = PlantError::kProtocol;
  if (err == ETIMEDOUT) {
    kind = PlantError::kTimeout;
  } else if (err < MODBUS_ENOBASE) {
    // a system error: the socket is gone
    kind = PlantError::kConnectionLost;
    link_ok_ = false;
  }
  return Fail(kind, "%s modbus-tcp://%s:%d: %s", what, options_.host.c_str(), options_.port,
              modbus_strerror(err));
}

PlantError ModbusTcpPlant::OnConfigure() noexcept {
  const PlantError e = Connect();
  if (e != PlantError::kOk) return e;
  if (modbus_read_input_registers(ctx_, 0, kInputRegisterCount, inputs_.data()) !=
      kInputRegisterCount) {
    return TransportError("reading the input registers of");
  }
  const std::uint16_t version = inputs_[kIrMapVersion];
  if (version != kRegisterMapVersion) {
    WriteCommand(0.0, false, "safe command to");
    return Fail(PlantError::kMapVersionMismatch,
                "modbus-tcp://%s:%d: the unit has register map version %u (input register "
                "%d), this build speaks version %u (docs/register_map.md)",
                options_.host.c_str(), options_.port, static_cast<unsigned>(version), kIrMapVersion,
                static_cast<unsigned>(kRegisterMapVersion));
  }
  lockstep_ = (inputs_[kIrStatus] & kStatusLockstep) != 0;
  heartbeat_ = 0;
  return WriteCommand(0.0, false, "safe command to");
}

PlantError ModbusTcpPlant::OnActivate() noexcept { return WriteCommand(0.0, true, "enabling"); }

PlantError ModbusTcpPlant::OnRead(PlantReading& reading) noexcept {
  if (modbus_read_input_registers(ctx_, 0, kInputRegisterCount, inputs_.data()) !=
      kInputRegisterCount) {
    return TransportError("reading");
  }
  const SensorFrame f = DecodeSensorFrame(inputs_);
  if (f.map_version != kRegisterMapVersion) {
    return Fail(PlantError::kMapVersionMismatch, "the unit's map version changed to %u",
                static_cast<unsigned>(f.map_version));
  }
  reading = ReadingOfFrame(f);
  return PlantError::kOk;
}

PlantError ModbusTcpPlant::OnWrite(double valve_v) noexcept {
  return WriteCommand(valve_v, true, "writing");
}

PlantError ModbusTcpPlant::WriteCommand(double valve_v, bool enable, const char* what) noexcept {
  if (!EncodeCommandFrame({valve_v, ++heartbeat_, enable}, outputs_)) {
    return Fail(PlantError::kCommandRejected, "valve command %g V cannot be encoded", valve_v);
  }
  if (modbus_write_registers(ctx_, 0, kHoldingRegisterCount, outputs_.data()) !=
      kHoldingRegisterCount) {
    return TransportError(what);
  }
  return PlantError::kOk;
}

PlantError ModbusTcpPlant::OnDeactivate() noexcept {
  if (ctx_ != nullptr && link_ok_) {
    // a late reply to a timed-out request would be taken for this one's
    modbus_flush(ctx_);
    if (WriteCommand(0.0, false, "safe command to") == PlantError::kOk) return PlantError::kOk;
  }
  // the link is gone or the write failed: one fresh connection for the safe command
  const PlantError e = Connect();
  if (e != PlantError::kOk) return e;
  return WriteCommand(0.0, false, "safe command to");
}

}  // namespace pneumarm::io
