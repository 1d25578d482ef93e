#pragma once
// A Modbus TCP server (libmodbus) for the register map of register_map.hpp, serving
// a RegisterDevice to up to kMaxModbusClients clients from one thread: select() over
// the listening socket and the clients, the device ticked between requests. Nothing in
// it waits on a socket: requests are framed as they arrive, replies queue in a bounded
// per-client outbox sent without blocking, and a client that lets its unsent replies
// pass kMaxUnsentReplyBytes (it does not read them) is disconnected, so no client
// holds up another. Connections beyond the cap are accepted and closed at once.
// Writes take effect when they arrive; the device may refuse one (another connection
// owns the outputs), which is answered with exception 06 (server device busy). Two
// fault hooks for tests: replies sent late, and every connection dropped at a given
// run time.

#include <functional>
#include <limits>
#include <memory>
#include <string>

#include "pneumarm/io/hw/register_map.hpp"

namespace pneumarm::emulator {

// the clients served at once; one more is accepted and closed (a unit has one
// controller and a few monitors; the cap bounds the work a crowd of connections makes)
constexpr int kMaxModbusClients = 16;
// the unsent reply bytes a client may let pile up before it is disconnected: about
// a hundred replies of a period's read (37 bytes), far more than a client that reads
// its replies ever has outstanding
constexpr int kMaxUnsentReplyBytes = 4096;
// the connection-wise listen queue, so that a burst of connections is not dropped
// (and retried seconds later by TCP) before the server accepts or refuses them
constexpr int kListenBacklog = 512;

// a connection, numbered from 1 in the order they are accepted (never reused)
using ConnectionId = long;

// what the server serves; its calls come from the server's thread
class RegisterDevice {
 public:
  virtual ~RegisterDevice() = default;
  // the input registers for a read arriving at now_s (CLOCK_MONOTONIC [s])
  virtual void ReadInputs(double now_s, io::InputRegisters& regs) = 0;
  // the holding registers after a write by connection `from` arriving at now_s;
  // false: refused (the registers are left as they were)
  virtual bool WriteHolding(double now_s, const io::HoldingRegisters& regs,
                            ConnectionId from) = 0;
  // connection `who` closed at now_s (by either side)
  virtual void Disconnected(double now_s, ConnectionId who) = 0;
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
  // true when the address listened on is a loopback one (127.0.0.0/8, ::1)
  bool loopback() const noexcept { return loopback_; }
  // serves until `stop()` is true; it is polled at least every tick
  void Serve(const std::function<bool()>& stop);

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  bool loopback_ = false;
};

// CLOCK_MONOTONIC now [s]
double MonotonicNow_s() noexcept;

}  // namespace pneumarm::emulator
