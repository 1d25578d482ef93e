// The Modbus TCP server. Against a libmodbus client in this process, over a recording
// fake device: reads sample the device, writes reach it, a free port is chosen for
// port 0, a taken port is an InputError, and the drop hook closes the connections once
// while new ones are still accepted. Over raw sockets, serving the emulated unit:
// requests split over several segments or pipelined in one are answered in order;
// malformed ones get their Modbus exception code at once; a client that sends half a
// request or bytes that are not Modbus TCP holds up nobody else (libmodbus's own
// receive would block the thread for its 0.5 s byte timeout, and its exception path
// sleeps as long), and the latter loses its connection. A client that never reads its
// replies is disconnected while the others are answered and the unit's watchdog runs;
// a burst of 400 connections opens at once (the listen queue); a newcomer beyond the
// cap takes the slot of the longest silent connection (one that never completed a
// request first), so that sixteen slow-loris clients keep nobody out, and never the
// slot of the connection that enabled the outputs; a silent or slow-loris connection
// is closed after the idle timeout; the connection that enabled the outputs owns
// them, the others' writes get exception 06 and are counted.

#include "pneumarm/emulator/modbus_server.hpp"

#include <arpa/inet.h>
#include <errno.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <modbus/modbus.h>
#include <netinet/in.h>
#include <poll.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <iostream>
#include <limits>
#include <memory>
#include <mutex>
#include <string>
#include <thread>
#include <vector>

#include "pneumarm/input_error.hpp"
#include "raw_client.hpp"
#include "served_unit.hpp"

namespace pneumarm::emulator {
namespace {

// the register map and hardware-side names used here (io/hw)
using io::EncodeCommandFrame;
using io::HoldingRegisters;
using io::InputRegisters;
using io::kControlEnable;
using io::kHoldingRegisterCount;
using io::kHrHeartbeat;
using io::kHrValveCommand;
using io::kInputRegisterCount;
using io::kIrHeartbeat;
using io::kIrMapVersion;
using io::kIrPistonPosition;
using io::kIrValveApplied;
using io::kRegisterMapVersion;

// a device whose inputs count up, recording the writes it gets
class FakeDevice final : public RegisterDevice {
 public:
  void ReadInputs(double, InputRegisters& regs) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++reads_;
    for (int i = 0; i < kInputRegisterCount; ++i) regs[i] = static_cast<std::uint16_t>(100 + i);
    regs[kIrHeartbeat] = static_cast<std::uint16_t>(reads_);
  }
  bool WriteHolding(double, const HoldingRegisters& regs, ConnectionId) override {
    std::lock_guard<std::mutex> lock(mutex_);
    last_write_ = regs;
    ++writes_;
    return true;
  }
  void Disconnected(double, ConnectionId) override {}
  ConnectionId Owner() const override { return 0; }
  void Tick(double) override {
    std::lock_guard<std::mutex> lock(mutex_);
    if (started_) {
      ticked_after_start_ = true;
      ticked_.notify_all();
    }
  }
  // the run starts at Start(): NaN before, 1 s after
  double RunTime_s(double) const override {
    return started_ ? 1.0 : std::numeric_limits<double>::quiet_NaN();
  }

  void Start() { started_ = true; }
  // blocks until the server ticked the device after Start()
  void WaitForTickAfterStart() {
    std::unique_lock<std::mutex> lock(mutex_);
    ticked_.wait(lock, [this] { return ticked_after_start_; });
  }
  HoldingRegisters last_write() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return last_write_;
  }
  int writes() const {
    std::lock_guard<std::mutex> lock(mutex_);
    return writes_;
  }

 private:
  mutable std::mutex mutex_;
  std::condition_variable ticked_;
  int reads_ = 0;
  int writes_ = 0;
  HoldingRegisters last_write_{};
  std::atomic<bool> started_{false};
  bool ticked_after_start_ = false;
};

// the server on a free loopback port, served from a thread until destroyed
class Served {
 public:
  explicit Served(const ServerFaults& faults = {})
      : server_("127.0.0.1", 0, device_, faults, 0.002),
        thread_([this] { server_.Serve([this] { return stop_.load(); }); }) {}
  ~Served() {
    stop_ = true;
    thread_.join();
  }
  int port() const { return server_.port(); }
  FakeDevice& device() { return device_; }

 private:
  FakeDevice device_;
  ModbusServer server_;
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// a connected libmodbus client
class Client {
 public:
  explicit Client(int port) : ctx_(modbus_new_tcp("127.0.0.1", port)) {
    modbus_set_response_timeout(ctx_, 2, 0);  // generous: function, not speed
  }
  ~Client() {
    modbus_close(ctx_);
    modbus_free(ctx_);
  }
  bool Connect() { return modbus_connect(ctx_) == 0; }
  void Reconnect() {
    modbus_close(ctx_);
    ASSERT_TRUE(Connect());
  }
  int ReadInputs(InputRegisters& regs) {
    return modbus_read_input_registers(ctx_, 0, kInputRegisterCount, regs.data());
  }
  int WriteHolding(const HoldingRegisters& regs) {
    return modbus_write_registers(ctx_, 0, kHoldingRegisterCount, regs.data());
  }
  int WriteOne(int address, std::uint16_t value) {
    return modbus_write_register(ctx_, address, value);
  }

 private:
  modbus_t* ctx_;
};

TEST(ModbusServer, ReadsSampleTheDeviceAndWritesReachIt) {
  Served served;
  EXPECT_GT(served.port(), 0);  // port 0: the system chose a free one
  Client client(served.port());
  ASSERT_TRUE(client.Connect());
  InputRegisters in{};
  ASSERT_EQ(client.ReadInputs(in), kInputRegisterCount);
  EXPECT_EQ(in[kIrPistonPosition], 100);
  EXPECT_EQ(in[kIrMapVersion], 100 + kIrMapVersion);
  const std::uint16_t first_heartbeat = in[kIrHeartbeat];
  ASSERT_EQ(client.ReadInputs(in), kInputRegisterCount);
  EXPECT_EQ(in[kIrHeartbeat], first_heartbeat + 1);  // each read samples the device anew

  const HoldingRegisters out = {1250, 7, kControlEnable};
  ASSERT_EQ(client.WriteHolding(out), kHoldingRegisterCount);
  EXPECT_EQ(served.device().last_write(), out);
  // a single-register write changes that register, the others stay
  ASSERT_EQ(client.WriteOne(kHrHeartbeat, 8), 1);
  EXPECT_EQ(served.device().last_write(), (HoldingRegisters{1250, 8, kControlEnable}));
  EXPECT_EQ(served.device().writes(), 2);
  // beyond the map: refused with an exception reply, the device not written
  EXPECT_EQ(client.WriteOne(kHoldingRegisterCount, 1), -1);
  EXPECT_EQ(served.device().writes(), 2);
}

TEST(ModbusServer, ServesSeveralClients) {
  Served served;
  Client a(served.port()), b(served.port());
  ASSERT_TRUE(a.Connect());
  ASSERT_TRUE(b.Connect());
  InputRegisters in{};
  EXPECT_EQ(a.ReadInputs(in), kInputRegisterCount);
  EXPECT_EQ(b.ReadInputs(in), kInputRegisterCount);
  EXPECT_EQ(a.ReadInputs(in), kInputRegisterCount);
}

TEST(ModbusServer, ATakenPortIsAnInputError) {
  Served served;
  FakeDevice other;
  try {
    ModbusServer second("127.0.0.1", served.port(), other, ServerFaults{}, 0.002);
    FAIL() << "the port is taken";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("cannot listen"), std::string::npos) << e.what();
  }
}

TEST(ModbusServer, TheDropHookClosesTheConnectionsOnceAndNewOnesAreAccepted) {
  ServerFaults faults;
  faults.drop_after_s = 0.5;  // run time; the fake's run is at 1 s once started
  Served served(faults);
  Client client(served.port());
  ASSERT_TRUE(client.Connect());
  InputRegisters in{};
  ASSERT_EQ(client.ReadInputs(in), kInputRegisterCount);  // before the run: served
  served.device().Start();
  // the drop follows the first tick of the run, before the server reads any request
  served.device().WaitForTickAfterStart();
  EXPECT_EQ(client.ReadInputs(in), -1);
  client.Reconnect();
  EXPECT_EQ(client.ReadInputs(in), kInputRegisterCount);
  EXPECT_EQ(client.ReadInputs(in), kInputRegisterCount);  // only once
}

std::uint16_t TransactionOf(const Bytes& response) {
  return static_cast<std::uint16_t>((response.at(0) << 8) | response.at(1));
}

// the function byte and, for an exception (function | 0x80), its code
std::pair<int, int> FunctionAndCode(const Bytes& response) {
  return {response.at(7), response.size() > 8 ? response.at(8) : -1};
}

constexpr double kGenerous_s = 2.0;  // a receive that must succeed
// what another client may wait while one holds up the server: well under the 0.5 s
// that libmodbus's blocking receive and exception path take, well above this
// machine's usual scheduling delays
constexpr double kNotHeldUp_s = 0.3;

TEST(ModbusServer, SplitAndPipelinedRequestsAreAnsweredInOrder) {
  Unit unit(DeviceOptions{}, ServerFaults{});
  RawClient c(unit.port(), kGenerous_s);
  ASSERT_TRUE(c.connected());
  const Bytes read = Read(9, kReadInput, 0, kInputRegisterCount);
  // the request in two segments, the second after a pause
  c.Send(Bytes(read.begin(), read.begin() + 5));
  std::this_thread::sleep_for(std::chrono::milliseconds(50));
  c.Send(Bytes(read.begin() + 5, read.end()));
  Bytes r = c.Receive();
  ASSERT_EQ(r.size(), 9u + 2 * kInputRegisterCount);  // header, function, byte count, data
  EXPECT_EQ(TransactionOf(r), 9);
  EXPECT_EQ(r[7], kReadInput);
  // map version in input register 13
  EXPECT_EQ((r[9 + 2 * kIrMapVersion] << 8) | r[10 + 2 * kIrMapVersion], kRegisterMapVersion);
  // two requests in one segment: two responses, in order
  Bytes both = Read(10, kReadHolding, 0, kHoldingRegisterCount);
  const Bytes second = Read(11, kReadInput, 0, 1);
  both.insert(both.end(), second.begin(), second.end());
  c.Send(both);
  r = c.Receive();
  EXPECT_EQ(TransactionOf(r), 10);
  EXPECT_EQ(r.size(), 9u + 2 * kHoldingRegisterCount);
  r = c.Receive();
  EXPECT_EQ(TransactionOf(r), 11);
  EXPECT_EQ(r.size(), 11u);
}

TEST(ModbusServer, MalformedRequestsGetTheirExceptionCodeAtOnce) {
  Unit unit(DeviceOptions{}, ServerFaults{});
  RawClient c(unit.port(), kNotHeldUp_s);
  ASSERT_TRUE(c.connected());
  const auto ask = [&c](const Bytes& request) {
    c.Send(request);
    const Bytes r = c.Receive();
    return r.size() >= 9 ? FunctionAndCode(r) : std::pair<int, int>{-1, -1};
  };
  // a function the unit does not have (read device identification)
  EXPECT_EQ(ask(Request(1, {kDeviceIdentification, 0x0e, 0x01, 0x00})), std::make_pair(0xab, 1));
  // more registers than a read may carry
  EXPECT_EQ(ask(Read(2, kReadInput, 0, 200)), std::make_pair(0x84, 3));
  // registers beyond the map
  EXPECT_EQ(ask(Read(3, kReadInput, kInputRegisterCount - 2, 4)), std::make_pair(0x84, 2));
  // a write whose byte count disagrees with its register count
  EXPECT_EQ(ask(Request(4, {kWriteMultiple, 0, 0, 0, 3, 4, 0, 0, 0, 0})), std::make_pair(0x90, 3));
  // none of them reached the device: the valve was never commanded
  unit.Stop();
  EXPECT_FALSE(unit.Report().run_started);
  EXPECT_EQ(unit.Report().writes, 0);
}

TEST(ModbusServer, AHalfRequestOrGarbageHoldsUpNoOtherClient) {
  Unit unit(DeviceOptions{}, ServerFaults{});
  RawClient half(unit.port(), kGenerous_s);
  RawClient garbage(unit.port(), kGenerous_s);
  RawClient other(unit.port(), kNotHeldUp_s);
  ASSERT_TRUE(half.connected() && garbage.connected() && other.connected());
  const Bytes read = Read(1, kReadInput, 0, kInputRegisterCount);
  half.Send(Bytes(read.begin(), read.begin() + 8));  // the rest never comes
  garbage.Send(Bytes{'n', 'o', 't', ' ', 'm', 'o', 'd', 'b', 'u', 's', '\r', '\n'});
  for (std::uint16_t k = 0; k < 20; ++k) {
    other.Send(Read(k, kReadInput, 0, kInputRegisterCount));
    const Bytes r = other.Receive();
    ASSERT_EQ(r.size(), 9u + 2 * kInputRegisterCount) << "request " << k;
    EXPECT_EQ(TransactionOf(r), k);
  }
  // a stream that is not Modbus TCP cannot be resynchronised: the unit drops it
  EXPECT_TRUE(garbage.ClosedByPeer());
  // the half request still completes when its rest arrives
  half.Send(Bytes(read.begin() + 8, read.end()));
  EXPECT_EQ(TransactionOf(half.Receive()), 1);
}

// a libmodbus client's write of the command frame; -1 and errno when refused
int WriteCommand(modbus_t* ctx, double valve_v, std::uint16_t heartbeat, bool enable) {
  HoldingRegisters regs{};
  EncodeCommandFrame({valve_v, heartbeat, enable}, regs);
  return modbus_write_registers(ctx, 0, kHoldingRegisterCount, regs.data());
}

// waits for `condition` with a generous deadline; its last value
template <typename F>
bool Eventually(F condition, double deadline_s = 10.0) {
  const double until_s = MonotonicNow_s() + deadline_s;
  while (!condition()) {
    if (MonotonicNow_s() > until_s) return false;
    std::this_thread::sleep_for(std::chrono::milliseconds(2));
  }
  return true;
}

TEST(ModbusServer, AClientThatNeverReadsIsDroppedWhileOthersAreServed) {
  Unit unit(DeviceOptions{}, ServerFaults{});
  Client controller(unit.port());
  ASSERT_TRUE(controller.Connect());
  // a client that pipelines reads and never reads a reply, with a small receive
  // buffer so that its replies back up at once
  RawClient flooder(unit.port(), kGenerous_s, 4096);
  RawClient good(unit.port(), kGenerous_s);
  ASSERT_TRUE(flooder.connected() && good.connected());
  Bytes burst;
  for (std::uint16_t k = 0; k < 200; ++k) {
    const Bytes one = Read(k, kReadInput, 0, kInputRegisterCount);
    burst.insert(burst.end(), one.begin(), one.end());
  }
  long sent_bytes = 0;
  long flood_error = 0;
  double worst_s = 0.0;
  std::uint16_t transaction = 0;
  const double deadline_s = MonotonicNow_s() + 20.0;
  // the flood until its connection is closed under it (or the deadline)
  while (flood_error == 0 && MonotonicNow_s() < deadline_s) {
    const long r = flooder.SendSome(burst);
    if (r > 0) sent_bytes += r;
    if (r < 0 && r != -EAGAIN && r != -EWOULDBLOCK) flood_error = -r;
    // meanwhile, the good client asks and is answered
    const double asked_s = MonotonicNow_s();
    good.Send(Read(++transaction, kReadInput, 0, kInputRegisterCount));
    const Bytes reply = good.Receive();
    ASSERT_EQ(reply.size(), 9u + 2 * kInputRegisterCount)
        << "request " << transaction << " after " << sent_bytes << " bytes of flood";
    ASSERT_EQ(TransactionOf(reply), transaction);
    worst_s = std::max(worst_s, MonotonicNow_s() - asked_s);
  }
  // the unit cut the flooder off: its next sends find the connection reset
  EXPECT_TRUE(flood_error == ECONNRESET || flood_error == EPIPE)
      << "flood error " << flood_error << " after " << sent_bytes << " bytes";
  std::cout << "[          ] flood of " << sent_bytes << " bytes, the good client's worst reply "
            << worst_s * 1e3 << " ms over " << transaction << " requests\n";
  // and a libmodbus client is served as before
  InputRegisters in{};
  EXPECT_EQ(controller.ReadInputs(in), kInputRegisterCount);
}

TEST(ModbusServer, AStalledServerStillCentresTheValveWithinTheWatchdogTime) {
  DeviceOptions device;
  device.watchdog_timeout_s = 0.050;
  Unit unit(device, ServerFaults{});
  modbus_t* ctx = modbus_new_tcp("127.0.0.1", unit.port());
  modbus_set_response_timeout(ctx, 2, 0);
  ASSERT_EQ(modbus_connect(ctx), 0);
  ASSERT_EQ(WriteCommand(ctx, 2.0, 1, true), kHoldingRegisterCount);
  // no more commands; a flooder keeps the server as busy as it can
  RawClient flooder(unit.port(), kGenerous_s, 4096);
  Bytes burst;
  for (std::uint16_t k = 0; k < 200; ++k) {
    const Bytes one = Read(k, kReadInput, 0, kInputRegisterCount);
    burst.insert(burst.end(), one.begin(), one.end());
  }
  const bool tripped = Eventually([&] {
    flooder.SendSome(burst);
    return unit.Report().watchdog_tripped;
  });
  modbus_close(ctx);
  modbus_free(ctx);
  ASSERT_TRUE(tripped);
  const DeviceReport r = unit.Report();
  EXPECT_EQ(r.applied_v, 0.0);
  // at the first tick after the timeout (run time; the clock ticks every 1.8 ms and a
  // busy machine may be late: this is the order of magnitude, not a latency figure)
  EXPECT_GE(r.watchdog_trip_run_s, device.watchdog_timeout_s);
  EXPECT_LT(r.watchdog_trip_run_s, 1.0);
}

// no idle timeout: only the slots' policy decides who is served
ConnectionLimits NoIdleTimeout() {
  ConnectionLimits limits;
  limits.idle_timeout_s = std::numeric_limits<double>::infinity();
  return limits;
}

TEST(ModbusServer, ANewcomerBeyondTheCapTakesTheSlotOfTheLongestSilentClient) {
  Unit unit(DeviceOptions{}, ServerFaults{}, NoIdleTimeout());
  std::vector<std::unique_ptr<RawClient>> clients;
  for (int k = 0; k < kMaxModbusClients; ++k) {
    clients.push_back(std::make_unique<RawClient>(unit.port(), kGenerous_s));
    ASSERT_TRUE(clients.back()->connected());
  }
  // each asks once, in order: client 0 has been silent the longest
  for (std::uint16_t k = 0; k < kMaxModbusClients; ++k) {
    clients[k]->Send(Read(k, kReadInput, 0, 1));
    EXPECT_EQ(TransactionOf(clients[k]->Receive()), k) << "client " << k;
  }
  // one more: served, in client 0's slot (before, it was closed unanswered)
  RawClient newcomer(unit.port(), kGenerous_s);
  ASSERT_TRUE(newcomer.connected());
  newcomer.Send(Read(77, kReadInput, 0, 1));
  EXPECT_EQ(TransactionOf(newcomer.Receive()), 77);
  EXPECT_TRUE(clients[0]->ClosedByPeer());
  for (std::uint16_t k = 1; k < kMaxModbusClients; ++k) {
    clients[k]->Send(Read(k, kReadInput, 0, 1));
    EXPECT_EQ(TransactionOf(clients[k]->Receive()), k) << "client " << k;
  }
  // a connection that never completed a request goes before any that did, however
  // recently it came. `silent` takes the slot of the newcomer (now silent the longest:
  // the others asked after it), the next one the slot of `silent`
  RawClient silent(unit.port(), kGenerous_s);
  ASSERT_TRUE(silent.connected());
  RawClient next(unit.port(), kGenerous_s);
  next.Send(Read(78, kReadInput, 0, 1));
  EXPECT_EQ(TransactionOf(next.Receive()), 78);
  EXPECT_TRUE(newcomer.ClosedByPeer());
  EXPECT_TRUE(silent.ClosedByPeer());
  EXPECT_EQ(ClosedByServer(clients), 1);
  const ConnectionCounts counts = unit.connections();
  EXPECT_EQ(counts.evicted, 3);
  EXPECT_EQ(counts.timed_out, 0);
}

TEST(ModbusServer, SlowLorisClientsInEverySlotKeepNoNewcomerOut) {
  // sixteen clients that send a byte every 0.1 s of a request never completed (the
  // request announces 253 bytes: 26 s at this pace) hold every slot: the newcomer is
  // served all the same, in the slot of the oldest of them; with the former policy
  // it was closed unanswered for as long as they stayed
  Unit unit(DeviceOptions{}, ServerFaults{}, NoIdleTimeout());
  std::vector<std::unique_ptr<RawClient>> loris;
  for (int k = 0; k < kMaxModbusClients; ++k) {
    loris.push_back(std::make_unique<RawClient>(unit.port(), kGenerous_s));
    ASSERT_TRUE(loris.back()->connected());
  }
  const SlowLoris sending(loris, 0.1);
  std::vector<std::unique_ptr<RawClient>> newcomers;
  for (std::uint16_t k = 0; k < 4; ++k) {
    newcomers.push_back(std::make_unique<RawClient>(unit.port(), kGenerous_s));
    ASSERT_TRUE(newcomers.back()->connected());
    newcomers.back()->Send(Read(k, kReadInput, 0, 1));
    EXPECT_EQ(TransactionOf(newcomers.back()->Receive()), k) << "newcomer " << k;
  }
  // each took the slot of a slow-loris client, the oldest first
  EXPECT_EQ(unit.connections().evicted, 4);
  EXPECT_EQ(ClosedByServer(loris), 4);
  EXPECT_EQ(ClosedByServer(newcomers), 0);
}

TEST(ModbusServer, TheOwnersSlotIsNeverTakenByReadingOrIdleClients) {
  DeviceOptions device;
  device.watchdog_timeout_s = 10.0;  // only the slots may stop the valve here
  Unit unit(device, ServerFaults{}, NoIdleTimeout());
  modbus_t* owner = modbus_new_tcp("127.0.0.1", unit.port());
  modbus_set_response_timeout(owner, 2, 0);
  ASSERT_EQ(modbus_connect(owner), 0);
  ASSERT_EQ(WriteCommand(owner, 1.0, 1, true), kHoldingRegisterCount);
  // then readers fill every slot and read, after the owner's last request: the owner
  // is the longest silent of them all
  std::vector<std::unique_ptr<RawClient>> readers;
  for (std::uint16_t k = 0; k < 2 * kMaxModbusClients; ++k) {
    readers.push_back(std::make_unique<RawClient>(unit.port(), kGenerous_s));
    ASSERT_TRUE(readers.back()->connected());
    readers.back()->Send(Read(k, kReadInput, 0, 1));
    EXPECT_EQ(TransactionOf(readers.back()->Receive()), k) << "reader " << k;
  }
  // and idle ones on top
  std::vector<std::unique_ptr<RawClient>> idle;
  for (int k = 0; k < kMaxModbusClients; ++k) {
    idle.push_back(std::make_unique<RawClient>(unit.port(), kGenerous_s));
  }
  // the owner still drives the valve on its connection
  EXPECT_EQ(WriteCommand(owner, 2.0, 2, true), kHoldingRegisterCount);
  const DeviceReport r = unit.Report();
  EXPECT_TRUE(r.enabled);
  EXPECT_EQ(r.applied_v, 2.0);
  EXPECT_EQ(r.refused_writes, 0);
  // the owner was never closed: its writes reached the unit without a reconnection
  EXPECT_EQ(r.writes, 2);
  // every connection beyond the slots replaced another, never the owner
  EXPECT_EQ(unit.connections().evicted, 1 + 3 * kMaxModbusClients - kMaxModbusClients);
  modbus_close(owner);
  modbus_free(owner);
}

TEST(ModbusServer, ASilentOrSlowLorisConnectionIsClosedAfterTheIdleTimeout) {
  ConnectionLimits limits;
  limits.idle_timeout_s = 0.3;
  Unit unit(DeviceOptions{}, ServerFaults{}, limits);
  // one sends nothing, one a byte every 20 ms of a request it never completes
  RawClient silent(unit.port(), 30.0);
  std::vector<std::unique_ptr<RawClient>> loris;
  loris.push_back(std::make_unique<RawClient>(unit.port(), 30.0));
  ASSERT_TRUE(silent.connected() && loris.front()->connected());
  const SlowLoris sending(loris, 0.02);
  // both are closed (a generous deadline: the outcome, not the time, is checked)
  EXPECT_TRUE(silent.ClosedByPeer());
  EXPECT_TRUE(Eventually([&] { return ClosedByServer(loris) == 1; }, 30.0));
  EXPECT_EQ(unit.connections().timed_out, 2);
  EXPECT_EQ(unit.connections().evicted, 0);
  // and a newcomer is served
  RawClient newcomer(unit.port(), kGenerous_s);
  newcomer.Send(Read(5, kReadInput, 0, 1));
  EXPECT_EQ(TransactionOf(newcomer.Receive()), 5);
}

TEST(ModbusServer, ABurstOfConnectionsWaitsInTheListenQueueAndTheExcessIsClosed) {
  // 400 connections at once while the server is not accepting (busy, or not yet
  // serving): the kernel completes the handshake of every one the listen queue holds,
  // so with the backlog of 512 all 400 open at once. With the former backlog of 5 the
  // rest waited for SYN retries (1, 3, 7 s ...: a burst of 400 took 41 s), and with
  // nobody accepting they would not open within the deadline below
  constexpr int kBurst = 400;
  static_assert(kBurst < kListenBacklog, "the burst fits the listen queue");
  FakeDevice device;
  ModbusServer server("127.0.0.1", 0, device, ServerFaults{}, 0.002);
  std::vector<int> fds;
  sockaddr_in addr{};
  addr.sin_family = AF_INET;
  addr.sin_port = htons(static_cast<std::uint16_t>(server.port()));
  addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
  for (int k = 0; k < kBurst; ++k) {
    const int fd = socket(AF_INET, SOCK_STREAM | SOCK_NONBLOCK, 0);
    ASSERT_GE(fd, 0);
    fds.push_back(fd);
    const int r = connect(fd, reinterpret_cast<sockaddr*>(&addr), sizeof(addr));
    ASSERT_TRUE(r == 0 || errno == EINPROGRESS) << "connection " << k << ": errno " << errno;
  }
  // every connection opens (a condition with a generous deadline, not a time)
  const auto deadline = std::chrono::steady_clock::now() + std::chrono::seconds(20);
  int open = 0;
  std::vector<bool> done(kBurst, false);
  while (open < kBurst && std::chrono::steady_clock::now() < deadline) {
    for (int k = 0; k < kBurst; ++k) {
      if (done[k]) continue;
      pollfd p{fds[k], POLLOUT, 0};
      if (poll(&p, 1, 0) == 1) {
        int error = 0;
        socklen_t size = sizeof(error);
        getsockopt(fds[k], SOL_SOCKET, SO_ERROR, &error, &size);
        EXPECT_EQ(error, 0) << "connection " << k;
        done[k] = true;
        ++open;
      }
    }
    if (open < kBurst) std::this_thread::sleep_for(std::chrono::milliseconds(10));
  }
  ASSERT_EQ(open, kBurst);
  // then the server serves: it takes them all, each beyond kMaxModbusClients in the
  // slot of the oldest (none has spoken yet): the last kMaxModbusClients are answered,
  // the rest closed
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.Serve([&] { return stop.load(); }); });
  int answered = 0, closed = 0;
  for (int k = 0; k < kBurst; ++k) {
    const int flags = fcntl(fds[k], F_GETFL);
    fcntl(fds[k], F_SETFL, flags & ~O_NONBLOCK);
    timeval tv{};
    tv.tv_sec = static_cast<time_t>(kGenerous_s);
    setsockopt(fds[k], SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
    const Bytes request = Read(static_cast<std::uint16_t>(k), kReadInput, 0, 1);
    send(fds[k], request.data(), request.size(), MSG_NOSIGNAL);
    std::uint8_t reply[64];
    const ssize_t r = recv(fds[k], reply, sizeof(reply), 0);
    if (r >= 2 && ((reply[0] << 8) | reply[1]) == k) {
      ++answered;
    } else if (r == 0 || (r < 0 && errno == ECONNRESET)) {
      ++closed;
    } else {
      ADD_FAILURE() << "connection " << k << ": recv " << r << ", errno " << errno;
    }
  }
  stop = true;
  serving.join();
  for (const int fd : fds) close(fd);
  EXPECT_EQ(answered, kMaxModbusClients);
  EXPECT_EQ(closed, kBurst - kMaxModbusClients);
}

TEST(ModbusServer, OneControllerOwnsTheValveOthersMayOnlyRead) {
  DeviceOptions device;
  device.watchdog_timeout_s = 10.0;  // only ownership may stop the valve here
  Unit unit(device, ServerFaults{});
  modbus_t* a = modbus_new_tcp("127.0.0.1", unit.port());
  modbus_t* b = modbus_new_tcp("127.0.0.1", unit.port());
  for (modbus_t* ctx : {a, b}) {
    modbus_set_response_timeout(ctx, 2, 0);
    ASSERT_EQ(modbus_connect(ctx), 0);
  }
  ASSERT_EQ(WriteCommand(a, 1.0, 1, true), kHoldingRegisterCount);
  // B writes 2 V while A holds the outputs: refused with "server device busy"
  errno = 0;
  EXPECT_EQ(WriteCommand(b, 2.0, 9, true), -1);
  EXPECT_EQ(errno, EMBXSBUSY) << modbus_strerror(errno);
  EXPECT_EQ(modbus_write_register(b, kHrValveCommand, 2000), -1);
  EXPECT_EQ(errno, EMBXSBUSY);
  // B reads what the valve gets: still A's 1 V, and the holding registers are A's
  std::array<std::uint16_t, kInputRegisterCount> in{};
  ASSERT_EQ(modbus_read_input_registers(b, 0, kInputRegisterCount, in.data()), kInputRegisterCount);
  EXPECT_EQ(in[kIrValveApplied], 1000);
  std::array<std::uint16_t, kHoldingRegisterCount> held{};
  ASSERT_EQ(modbus_read_registers(b, 0, kHoldingRegisterCount, held.data()), kHoldingRegisterCount);
  EXPECT_EQ(held[kHrValveCommand], 1000);
  DeviceReport r = unit.Report();
  EXPECT_EQ(r.refused_writes, 2);
  EXPECT_EQ(r.applied_v, 1.0);
  // A's connection drops: the valve centres and the outputs are free
  modbus_close(a);
  ASSERT_TRUE(Eventually([&] { return !unit.Report().enabled; }));
  EXPECT_EQ(unit.Report().applied_v, 0.0);
  EXPECT_EQ(WriteCommand(b, 0.5, 1, true), kHoldingRegisterCount);
  EXPECT_EQ(unit.Report().applied_v, 0.5);
  // and B, now the owner, lets go by disabling: A (reconnected) may take over
  ASSERT_EQ(modbus_connect(a), 0);
  EXPECT_EQ(WriteCommand(a, 0.0, 2, true), -1);
  EXPECT_EQ(WriteCommand(b, 0.0, 2, false), kHoldingRegisterCount);
  EXPECT_EQ(WriteCommand(a, 0.0, 3, true), kHoldingRegisterCount);
  for (modbus_t* ctx : {a, b}) {
    modbus_close(ctx);
    modbus_free(ctx);
  }
}

}  // namespace
}  // namespace pneumarm::emulator
