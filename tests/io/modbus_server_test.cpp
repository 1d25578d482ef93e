// The Modbus TCP server against a libmodbus client in this process, over a recording
// fake device: reads sample the device, writes reach it, a free port is chosen for
// port 0, a taken port is an InputError, and the drop hook closes the connections once
// while new ones are still accepted.

#include "pneumarm/io/modbus_server.hpp"

#include <gtest/gtest.h>
#include <modbus/modbus.h>

#include <atomic>
#include <condition_variable>
#include <limits>
#include <mutex>
#include <string>
#include <thread>

#include "pneumarm/config/input_error.hpp"

namespace pneumarm::io {
namespace {

// a device whose inputs count up, recording the writes it gets
class FakeDevice final : public RegisterDevice {
 public:
  void ReadInputs(double, InputRegisters& regs) override {
    std::lock_guard<std::mutex> lock(mutex_);
    ++reads_;
    for (int i = 0; i < kInputRegisterCount; ++i) regs[i] = static_cast<std::uint16_t>(100 + i);
    regs[kIrHeartbeat] = static_cast<std::uint16_t>(reads_);
  }
  void WriteHolding(double, const HoldingRegisters& regs) override {
    std::lock_guard<std::mutex> lock(mutex_);
    last_write_ = regs;
    ++writes_;
  }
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

}  // namespace
}  // namespace pneumarm::io
