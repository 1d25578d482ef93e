// The Modbus TCP server over raw sockets: requests split over several segments or
// pipelined in one are answered in order; malformed ones get their Modbus exception
// code at once; a client that sends half a request or bytes that are not Modbus TCP
// holds up nobody else (libmodbus's own receive would block the thread for its 0.5 s
// byte timeout, and its exception path sleeps as long), and the latter loses its
// connection.

#include "pneumarm/io/modbus_server.hpp"

#include <arpa/inet.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <chrono>
#include <cstdint>
#include <thread>
#include <vector>

#include "served_unit.hpp"

namespace pneumarm::io {
namespace {

using Bytes = std::vector<std::uint8_t>;

// function codes of the Modbus application protocol (1.1b3)
constexpr std::uint8_t kReadHolding = 0x03;
constexpr std::uint8_t kReadInput = 0x04;
constexpr std::uint8_t kWriteMultiple = 0x10;
constexpr std::uint8_t kDeviceIdentification = 0x2b;

// a Modbus TCP request: MBAP header (transaction, protocol 0, length, unit 1) + PDU
Bytes Request(std::uint16_t transaction, const Bytes& pdu) {
  const auto following = static_cast<std::uint16_t>(pdu.size() + 1);
  Bytes adu;
  adu.reserve(7 + pdu.size());
  for (const std::uint16_t word : {transaction, std::uint16_t{0}, following}) {
    adu.push_back(static_cast<std::uint8_t>(word >> 8));
    adu.push_back(static_cast<std::uint8_t>(word & 0xff));
  }
  adu.push_back(1);  // unit id
  for (const std::uint8_t byte : pdu) adu.push_back(byte);
  return adu;
}

// a read of `count` registers from `address` with function `function`
Bytes Read(std::uint16_t transaction, std::uint8_t function, std::uint16_t address,
           std::uint16_t count) {
  return Request(
      transaction,
      {function, static_cast<std::uint8_t>(address >> 8), static_cast<std::uint8_t>(address & 0xff),
       static_cast<std::uint8_t>(count >> 8), static_cast<std::uint8_t>(count & 0xff)});
}

// a raw TCP connection to the unit; every receive waits at most `timeout_s`
class RawClient {
 public:
  RawClient(int port, double timeout_s) : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    sockaddr_in addr{};
    addr.sin_family = AF_INET;
    addr.sin_port = htons(static_cast<std::uint16_t>(port));
    addr.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    connected_ = connect(fd_, reinterpret_cast<sockaddr*>(&addr), sizeof(addr)) == 0;
    timeval tv{};
    tv.tv_sec = static_cast<time_t>(timeout_s);
    tv.tv_usec = static_cast<suseconds_t>((timeout_s - static_cast<double>(tv.tv_sec)) * 1e6);
    setsockopt(fd_, SOL_SOCKET, SO_RCVTIMEO, &tv, sizeof(tv));
  }
  ~RawClient() { close(fd_); }
  RawClient(const RawClient&) = delete;
  RawClient& operator=(const RawClient&) = delete;

  bool connected() const { return connected_; }
  void Send(const Bytes& bytes) const {
    ASSERT_EQ(send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL),
              static_cast<ssize_t>(bytes.size()));
  }
  // one whole response (by its MBAP length); empty if the connection closed or the
  // timeout passed first
  Bytes Receive() const {
    Bytes header = Exactly(6);
    if (header.size() < 6) return {};
    const Bytes rest = Exactly((header[4] << 8) | header[5]);
    header.insert(header.end(), rest.begin(), rest.end());
    return header;
  }
  // true when the server closed the connection (recv returns 0)
  bool ClosedByPeer() const {
    std::uint8_t byte = 0;
    return recv(fd_, &byte, 1, 0) == 0;
  }

 private:
  Bytes Exactly(int n) const {
    Bytes out(static_cast<std::size_t>(n));
    int got = 0;
    while (got < n) {
      const ssize_t r = recv(fd_, out.data() + got, static_cast<std::size_t>(n - got), 0);
      if (r <= 0) break;
      got += static_cast<int>(r);
    }
    out.resize(static_cast<std::size_t>(got));
    return out;
  }

  int fd_;
  bool connected_ = false;
};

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

}  // namespace
}  // namespace pneumarm::io
