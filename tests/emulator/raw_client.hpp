#pragma once
// Modbus TCP at the byte level for the I/O tests: requests built by hand (MBAP header
// and PDU) and a raw TCP connection to the unit that sends and receives them, so that
// a test can send half a request, garbage, or nothing at all.

#include <arpa/inet.h>
#include <errno.h>
#include <gtest/gtest.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <sys/time.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cstdint>
#include <memory>
#include <thread>
#include <vector>

namespace pneumarm::emulator {

using Bytes = std::vector<std::uint8_t>;

// function codes of the Modbus application protocol (1.1b3)
constexpr std::uint8_t kReadHolding = 0x03;
constexpr std::uint8_t kReadInput = 0x04;
constexpr std::uint8_t kWriteMultiple = 0x10;
constexpr std::uint8_t kDeviceIdentification = 0x2b;

// a Modbus TCP request: MBAP header (transaction, protocol 0, length, unit 1) + PDU
inline Bytes Request(std::uint16_t transaction, const Bytes& pdu) {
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
inline Bytes Read(std::uint16_t transaction, std::uint8_t function, std::uint16_t address,
           std::uint16_t count) {
  return Request(
      transaction,
      {function, static_cast<std::uint8_t>(address >> 8), static_cast<std::uint8_t>(address & 0xff),
       static_cast<std::uint8_t>(count >> 8), static_cast<std::uint8_t>(count & 0xff)});
}

// the first bytes of a request that announces the longest PDU (253 bytes): a
// slow-loris client sends them a byte at a time and never completes the request
inline Bytes SlowLorisRequest() {
  Bytes adu = Request(1, Bytes(253, 0));
  adu[7] = kReadInput;
  return adu;
}

// a raw TCP connection to the unit; every receive waits at most `timeout_s`
class RawClient {
 public:
  // receive_buffer_bytes > 0: that SO_RCVBUF (so that unread replies back up soon)
  RawClient(int port, double timeout_s, int receive_buffer_bytes = 0)
      : fd_(socket(AF_INET, SOCK_STREAM, 0)) {
    if (receive_buffer_bytes > 0) {
      setsockopt(fd_, SOL_SOCKET, SO_RCVBUF, &receive_buffer_bytes, sizeof(receive_buffer_bytes));
    }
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
  // sends what the socket takes now, without waiting: the bytes sent, or -errno
  long SendSome(const Bytes& bytes) const {
    const ssize_t sent = send(fd_, bytes.data(), bytes.size(), MSG_NOSIGNAL | MSG_DONTWAIT);
    return sent >= 0 ? static_cast<long>(sent) : -static_cast<long>(errno);
  }
  int fd() const { return fd_; }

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

// sends the SlowLorisRequest of each of `clients`, one byte each per round, rounds
// `pause_s` apart, until destroyed; all but its last byte, so that no request ever
// completes (a client the server closed stops taking them)
class SlowLoris {
 public:
  SlowLoris(const std::vector<std::unique_ptr<RawClient>>& clients, double pause_s)
      : thread_([&clients, pause_s, this] {
          const Bytes bytes = SlowLorisRequest();
          for (std::size_t i = 0; !stop_; ++i) {
            if (i + 1 < bytes.size()) {
              for (const auto& c : clients) c->SendSome({bytes[i]});
            }
            std::this_thread::sleep_for(std::chrono::duration<double>(pause_s));
          }
        }) {}
  ~SlowLoris() {
    stop_ = true;
    thread_.join();
  }

 private:
  std::atomic<bool> stop_{false};
  std::thread thread_;
};

// how many of `clients` the server has closed (a read that would wait counts as open)
inline int ClosedByServer(const std::vector<std::unique_ptr<RawClient>>& clients) {
  int closed = 0;
  for (const auto& c : clients) {
    std::uint8_t byte = 0;
    const ssize_t r = recv(c->fd(), &byte, 1, MSG_DONTWAIT);
    if (r == 0 || (r < 0 && errno == ECONNRESET)) ++closed;
  }
  return closed;
}

}  // namespace pneumarm::emulator
