#pragma once
// A Modbus TCP server (libmodbus) for the register map of register_map.hpp, serving
// a RegisterDevice to up to kMaxModbusClients clients from one thread: select() over
// the listening socket and the clients, the device ticked between requests. Nothing in
// it waits on a socket: requests are framed as they arrive, replies queue in a bounded
// per-client outbox sent without blocking, and a client that lets its unsent replies
// pass kMaxUnsentReplyBytes (it does not read them) is disconnected, so no client
// holds up another. A connection that completes no request for the idle timeout is
// closed (ConnectionLimits); when every slot is taken, a newcomer takes the slot of
// the connection that has gone longest without a complete request, never the owner's
// (the connection that enabled the outputs, RegisterDevice::Owner), so that idle or
// slow clients can keep neither the controller nor anyone else out.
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

// the clients served at once (a unit has one controller and a few monitors; the cap
// bounds the work a crowd of connections makes); one more takes the slot of the
// longest silent connection that does not own the outputs
constexpr int kMaxModbusClients = 16;
// how long a connection may go without a complete request before it is closed [s];
// assumption: 10 s, an order of magnitude beyond a monitor polling once a second (a
// controller sends every control period), short enough that a crowd of silent or
// slow-loris connections (a byte now and then, never a whole request) frees its slots
// within seconds; I/O units make theirs configurable from seconds to minutes
constexpr double kDefaultIdleTimeout_s = 10.0;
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
  // the connection that owns the outputs (0: none): the server never evicts it
  virtual ConnectionId Owner() const = 0;
};

// how the server keeps its slots free for those who talk
struct ConnectionLimits {
  // a connection with no complete request for this long is closed, the owner's too
  // (its silence has long tripped the watchdog) [s]; infinity: never
  double idle_timeout_s = kDefaultIdleTimeout_s;
};

// what became of the connections, counted from the server's start
struct ConnectionCounts {
  long accepted = 0;
  long timed_out = 0;  // closed for the idle timeout
  long evicted = 0;    // closed to make room for a newcomer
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
               const ServerFaults& faults, double tick_s, const ConnectionLimits& limits = {});
  ~ModbusServer();
  ModbusServer(const ModbusServer&) = delete;
  ModbusServer& operator=(const ModbusServer&) = delete;

  // the port listened on
  int port() const noexcept { return port_; }
  // true when the address listened on is a loopback one (127.0.0.0/8, ::1)
  bool loopback() const noexcept { return loopback_; }
  // serves until `stop()` is true; it is polled at least every tick
  void Serve(const std::function<bool()>& stop);
  // the counts so far (any thread)
  ConnectionCounts counts() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
  int port_ = 0;
  bool loopback_ = false;
};

// CLOCK_MONOTONIC now [s]
double MonotonicNow_s() noexcept;

}  // namespace pneumarm::emulator
