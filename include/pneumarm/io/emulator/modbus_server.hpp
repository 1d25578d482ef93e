#pragma once
// A Modbus TCP server (libmodbus) for the register map of register_map.hpp, serving
// a RegisterDevice to any number of clients from one thread: select() over the
// listening socket and the clients, the device ticked between requests. Writes take
// effect when they arrive. Two fault hooks for tests: replies sent late, and every
// connection dropped at a given run time.

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "pneumarm/io/hw/register_map.hpp"

namespace pneumarm::io {

// what the server serves
class RegisterDevice {
 public:
  virtual ~RegisterDevice() = default;
  // the input registers for a read arriving at now_s (CLOCK_MONOTONIC [s])
  virtual void ReadInputs(double now_s, InputRegisters& regs) = 0;
  // the holding registers after a write arriving at now_s
  virtual void WriteHolding(double now_s, const HoldingRegisters& regs) = 0;
  // periodic work at now_s (physics, watchdog)
  virtual void Tick(double now_s) = 0;
  // time since the device's run started at now_s [s], NaN before (hooks count from it)
  virtual double RunTime_s(double now_s) const = 0;
};

// fault hooks, at run times [s] (infinity: never)
struct ServerFaults {
  double reply_delay_s = 0.0;  // extra wait before each reply once delay_after_s has passed
  double delay_after_s = std::numeric_limits<double>::infinity();
  // closes every connection once at this run time (new connections are still accepted)
  double drop_after_s = std::numeric_limits<double>::infinity();
};

class ModbusServer {
 public:
  // listens on host:port (port 0: any free port); throws InputError if it cannot
  ModbusServer(const std::string& host, int port, RegisterDevice& device,
               const ServerFaults& faults, double tick_s);
  ~ModbusServer();
  ModbusServer(const ModbusServer&) = delete;
  ModbusServer& operator=(const ModbusServer&) = delete;

  // the port listened on
  int port() const noexcept { return port_; }
  // serves until `stop()` is true; it is polled at least every tick
  void Serve(const std::function<bool()>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
};

// CLOCK_MONOTONIC now [s]
double MonotonicNow_s() noexcept;

}  // namespace pneumarm::io
