#include "pneumarm/emulator/modbus_server.hpp"

#include <arpa/inet.h>
#include <fcntl.h>
#include <modbus.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <atomic>
#include <cstdint>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <vector>

#include "pneumarm/input_error.hpp"

namespace pneumarm::emulator {

// the register map the server serves (io/hw/register_map.hpp)
using io::HoldingRegisters;
using io::InputRegisters;
using io::kHoldingRegisterCount;
using io::kInputRegisterCount;

double MonotonicNow_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

// Modbus TCP framing (MBAP header): transaction id, protocol id (0), length of what
// follows (unit id + PDU), unit id; the PDU is at most 253 bytes
constexpr int kMbapLength = 7;
constexpr int kMinFollowing = 2;    // unit id + function code
constexpr int kMaxFollowing = 254;  // unit id + 253-byte PDU
// the register counts a request may carry (Modbus application protocol 1.1b3)
constexpr int kMaxReadCount = 125;
constexpr int kMaxWriteCount = 123;

// one client connection: the bytes received of its next request, the reply it
// waits for, if delayed, the reply bytes not yet sent, and when it last completed a
// request (its acceptance until its first)
struct Client {
  int fd = -1;
  ConnectionId id = 0;
  double active_s = 0.0;   // CLOCK_MONOTONIC [s]
  bool requested = false;  // a complete request has come
  std::vector<std::uint8_t> outbox;
  std::array<std::uint8_t, 2 * MODBUS_TCP_MAX_ADU_LENGTH> inbox{};
  int inbox_length = 0;
  bool pending = false;
  double send_at_s = 0.0;
  int query_length = 0;
  std::array<std::uint8_t, MODBUS_TCP_MAX_ADU_LENGTH> query{};
};

std::uint16_t Word(const std::uint8_t* bytes) {
  return static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
}

// the Modbus exception code for a complete request (ADU of `length` bytes) this unit
// refuses before it reaches the device, 0 when it is well formed: functions other than
// 0x03, 0x04, 0x06, 0x10 are illegal, counts and byte counts must be consistent.
// Register addresses are left to modbus_reply (illegal data address)
int RefusalOf(const std::uint8_t* adu, int length) {
  const std::uint8_t* pdu = adu + kMbapLength;
  const int pdu_length = length - kMbapLength;
  const int function = pdu[0];
  switch (function) {
    case MODBUS_FC_READ_HOLDING_REGISTERS:
    case MODBUS_FC_READ_INPUT_REGISTERS: {
      if (pdu_length != 5) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
      const int count = Word(pdu + 3);
      return count >= 1 && count <= kMaxReadCount ? 0 : MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    }
    case MODBUS_FC_WRITE_SINGLE_REGISTER:
      return pdu_length == 5 ? 0 : MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    case MODBUS_FC_WRITE_MULTIPLE_REGISTERS: {
      if (pdu_length < 6) return MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
      const int count = Word(pdu + 3);
      const bool consistent = count >= 1 && count <= kMaxWriteCount && pdu[5] == 2 * count &&
                              pdu_length == 6 + 2 * count;
      return consistent ? 0 : MODBUS_EXCEPTION_ILLEGAL_DATA_VALUE;
    }
    default:
      return MODBUS_EXCEPTION_ILLEGAL_FUNCTION;
  }
}

}  // namespace

struct ModbusServer::Impl {
  RegisterDevice& device;
  ServerFaults faults;
  double tick_s;
  ConnectionLimits limits;
  std::atomic<long> accepted{0};
  std::atomic<long> timed_out{0};
  std::atomic<long> evicted{0};
  modbus_t* ctx = nullptr;
  modbus_mapping_t* mapping = nullptr;
  int listen_fd = -1;
  // libmodbus writes each reply into one end, the server takes it from the other
  // into the client's outbox: libmodbus's own send would block on a full socket
  int reply_fds[2] = {-1, -1};
  bool dropped = false;
  ConnectionId last_id = 0;
  std::vector<Client> clients;

  Impl(RegisterDevice& d, const ServerFaults& f, double tick, const ConnectionLimits& l)
      : device(d), faults(f), tick_s(tick), limits(l) {}

  ~Impl() {
    for (Client& c : clients) {
      if (c.fd >= 0) close(c.fd);
    }
    if (listen_fd >= 0) close(listen_fd);
    for (const int fd : reply_fds) {
      if (fd >= 0) close(fd);
    }
    if (mapping != nullptr) modbus_mapping_free(mapping);
    if (ctx != nullptr) modbus_free(ctx);
  }

  HoldingRegisters Holding() const {
    HoldingRegisters regs{};
    std::copy(mapping->tab_registers, mapping->tab_registers + kHoldingRegisterCount, regs.begin());
    return regs;
  }

  // applies the registers of a write request (0x06, 0x10) of connection `from` to the
  // device now; the request has passed RefusalOf, so its length matches its counts
  // (addresses are checked here, and left to modbus_reply's exception). False: the
  // device refused the write
  bool ApplyWrite(const std::uint8_t* q, ConnectionId from, double now_s) {
    const int h = kMbapLength;
    const int function = q[h];
    const int address = Word(q + h + 1);
    HoldingRegisters regs = Holding();
    if (function == MODBUS_FC_WRITE_SINGLE_REGISTER) {
      if (address >= kHoldingRegisterCount) return true;
      regs[address] = Word(q + h + 3);
    } else if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
      const int count = Word(q + h + 3);
      if (address + count > kHoldingRegisterCount) return true;
      for (int i = 0; i < count; ++i) regs[address + i] = Word(q + h + 6 + 2 * i);
    } else {
      return true;
    }
    if (!device.WriteHolding(now_s, regs, from)) return false;
    std::copy(regs.begin(), regs.end(), mapping->tab_registers);
    return true;
  }

  // what a well-formed request of connection `from` does when it arrives: reads sample
  // the device, writes reach it. The exception code when the device refused it, else 0
  int OnArrival(const std::uint8_t* q, ConnectionId from, double now_s) {
    const int function = q[kMbapLength];
    if (function == MODBUS_FC_READ_INPUT_REGISTERS) {
      InputRegisters regs{};
      device.ReadInputs(now_s, regs);
      std::copy(regs.begin(), regs.end(), mapping->tab_input_registers);
    } else if (!ApplyWrite(q, from, now_s)) {
      return MODBUS_EXCEPTION_SLAVE_OR_SERVER_BUSY;
    }
    return 0;
  }

  void Close(Client& c, double now_s) {
    if (c.fd < 0) return;
    close(c.fd);
    c.fd = -1;
    c.outbox.clear();
    device.Disconnected(now_s, c.id);
  }

  // sends what `c`'s outbox holds as far as its socket takes it, without waiting;
  // a client that lets more than kMaxUnsentReplyBytes pile up loses its connection
  void Flush(Client& c, double now_s) {
    while (c.fd >= 0 && !c.outbox.empty()) {
      const ssize_t sent = send(c.fd, c.outbox.data(), c.outbox.size(), MSG_DONTWAIT | MSG_NOSIGNAL);
      if (sent < 0) {
        if (errno == EINTR) continue;
        if (errno != EAGAIN && errno != EWOULDBLOCK) Close(c, now_s);  // broken
        break;
      }
      c.outbox.erase(c.outbox.begin(), c.outbox.begin() + sent);
    }
    if (c.fd >= 0 && c.outbox.size() > static_cast<std::size_t>(kMaxUnsentReplyBytes)) {
      Close(c, now_s);  // it does not read its replies
    }
  }

  // moves the reply libmodbus wrote (rc: its return) into `c`'s outbox and sends it
  void Queue(Client& c, int rc, double now_s) {
    std::array<std::uint8_t, MODBUS_TCP_MAX_ADU_LENGTH> reply{};
    for (;;) {
      const ssize_t got = recv(reply_fds[1], reply.data(), reply.size(), MSG_DONTWAIT);
      if (got <= 0) break;
      c.outbox.insert(c.outbox.end(), reply.begin(), reply.begin() + got);
    }
    if (rc < 0) {
      Close(c, now_s);
      return;
    }
    Flush(c, now_s);
  }

  void Reply(Client& c, double now_s) {
    c.pending = false;
    Queue(c, modbus_reply(ctx, c.query.data(), c.query_length, mapping), now_s);
  }

  void ReplyException(Client& c, const std::uint8_t* adu, int code, double now_s) {
    Queue(c, modbus_reply_exception(ctx, adu, static_cast<unsigned>(code)), now_s);
  }

  // one complete request of `c` (the ADU, `length` bytes)
  void Handle(Client& c, const std::uint8_t* adu, int length, double now_s) {
    // a request supersedes the late reply its client gave up waiting for
    c.pending = false;
    c.active_s = now_s;
    c.requested = true;
    if (const int refusal = RefusalOf(adu, length)) {
      // answered here: modbus_reply would sleep its response timeout (0.5 s) and
      // flush, stalling every other client of this thread
      ReplyException(c, adu, refusal, now_s);
      return;
    }
    if (const int refusal = OnArrival(adu, c.id, now_s)) {
      ReplyException(c, adu, refusal, now_s);
      return;
    }
    std::copy(adu, adu + length, c.query.begin());
    c.query_length = length;
    const double run_s = device.RunTime_s(now_s);
    if (faults.reply_delay_s > 0.0 && run_s >= faults.delay_after_s) {
      c.pending = true;
      c.send_at_s = now_s + faults.reply_delay_s;
    } else {
      Reply(c, now_s);
    }
  }

  // reads what `c` sent without blocking and handles every complete request in it. The
  // framing is done here, not by modbus_receive, which waits for the rest of a partial
  // request (up to its 0.5 s byte timeout) and so would stall the other clients
  void Receive(Client& c, double now_s) {
    const ssize_t got =
        recv(c.fd, c.inbox.data() + c.inbox_length,
             c.inbox.size() - static_cast<std::size_t>(c.inbox_length), MSG_DONTWAIT);
    if (got == 0 || (got < 0 && errno != EAGAIN && errno != EWOULDBLOCK && errno != EINTR)) {
      Close(c, now_s);  // closed by the client, or broken
      return;
    }
    if (got < 0) return;
    c.inbox_length += static_cast<int>(got);
    int used = 0;
    while (c.fd >= 0 && c.inbox_length - used >= kMbapLength) {
      const std::uint8_t* adu = c.inbox.data() + used;
      const int following = Word(adu + 4);
      if (Word(adu + 2) != 0 || following < kMinFollowing || following > kMaxFollowing) {
        Close(c, now_s);  // not Modbus TCP: the stream cannot be resynchronised
        return;
      }
      const int length = 6 + following;
      if (c.inbox_length - used < length) break;  // the rest is still on its way
      Handle(c, adu, length, now_s);
      used += length;
    }
    std::copy(c.inbox.begin() + used, c.inbox.begin() + c.inbox_length, c.inbox.begin());
    c.inbox_length -= used;
  }

  // closes every connection that has completed no request for the idle timeout
  void CloseSilent(double now_s) {
    for (Client& c : clients) {
      if (c.fd >= 0 && now_s - c.active_s > limits.idle_timeout_s) {
        ++timed_out;  // counted first: whoever sees the connection closed sees it counted
        Close(c, now_s);
      }
    }
  }

  // the open connection a newcomer may replace when every slot is taken: not the
  // owner's; of the others, one that never completed a request before one that did,
  // then the one silent the longest (the oldest, among those that never spoke).
  // Null when there is none (only the owner is open)
  Client* Evictable() {
    const ConnectionId owner = device.Owner();
    Client* victim = nullptr;
    for (Client& c : clients) {
      if (c.fd < 0 || (owner != 0 && c.id == owner)) continue;
      if (victim == nullptr || (!c.requested && victim->requested) ||
          (c.requested == victim->requested && c.active_s < victim->active_s)) {
        victim = &c;
      }
    }
    return victim;
  }

  // takes every connection waiting; beyond kMaxModbusClients, it takes the slot of
  // the Evictable connection (which sees its connection closed)
  void Accept(double now_s) {
    for (;;) {
      const int fd = accept4(listen_fd, nullptr, nullptr, SOCK_NONBLOCK | SOCK_CLOEXEC);
      if (fd < 0) return;
      const auto open = std::count_if(clients.begin(), clients.end(),
                                      [](const Client& c) { return c.fd >= 0; });
      if (open >= kMaxModbusClients) {
        Client* victim = Evictable();
        if (victim == nullptr) {
          close(fd);
          continue;
        }
        ++evicted;
        Close(*victim, now_s);
      }
      ++accepted;
      // the kernel's share of the unsent replies bounded too (it doubles the value),
      // so that a client that does not read shows within a few kilobytes
      const int send_buffer_bytes = kMaxUnsentReplyBytes;
      setsockopt(fd, SOL_SOCKET, SO_SNDBUF, &send_buffer_bytes, sizeof(send_buffer_bytes));
      Client c;
      c.fd = fd;
      c.id = ++last_id;
      c.active_s = now_s;
      clients.push_back(std::move(c));
    }
  }
};

ModbusServer::ModbusServer(const std::string& host, int port, RegisterDevice& device,
                           const ServerFaults& faults, double tick_s,
                           const ConnectionLimits& limits)
    : impl_(std::make_unique<Impl>(device, faults, tick_s, limits)) {
  const std::string where = host + ":" + std::to_string(port);
  const std::string service = std::to_string(port);
  impl_->ctx = modbus_new_tcp_pi(host.c_str(), service.c_str());
  impl_->mapping = modbus_mapping_new(0, 0, kHoldingRegisterCount, kInputRegisterCount);
  if (impl_->ctx == nullptr || impl_->mapping == nullptr) {
    throw InputError("the unit's server on " + where + ": " + modbus_strerror(errno));
  }
  impl_->listen_fd = modbus_tcp_pi_listen(impl_->ctx, kListenBacklog);
  if (impl_->listen_fd < 0) {
    throw InputError("the unit's server on " + where +
                     ": cannot listen: " + modbus_strerror(errno));
  }
  // accept() must not wait for a connection that was reset before it was taken
  fcntl(impl_->listen_fd, F_SETFL, fcntl(impl_->listen_fd, F_GETFL) | O_NONBLOCK);
  if (socketpair(AF_UNIX, SOCK_STREAM | SOCK_NONBLOCK | SOCK_CLOEXEC, 0, impl_->reply_fds) != 0) {
    throw InputError("the unit's server on " + where + ": " + std::strerror(errno));
  }
  modbus_set_socket(impl_->ctx, impl_->reply_fds[0]);
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  getsockname(impl_->listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
  if (addr.ss_family == AF_INET6) {
    const auto* a6 = reinterpret_cast<const sockaddr_in6*>(&addr);
    port_ = ntohs(a6->sin6_port);
    const std::uint8_t* b = a6->sin6_addr.s6_addr;
    // ::1, or 127.0.0.0/8 mapped to IPv6
    loopback_ = IN6_IS_ADDR_LOOPBACK(&a6->sin6_addr) ||
                (IN6_IS_ADDR_V4MAPPED(&a6->sin6_addr) && b[12] == 127);
  } else {
    const auto* a4 = reinterpret_cast<const sockaddr_in*>(&addr);
    port_ = ntohs(a4->sin_port);
    loopback_ = (ntohl(a4->sin_addr.s_addr) >> 24) == 127;
  }
  InputRegisters regs{};
  device.ReadInputs(MonotonicNow_s(), regs);
  std::copy(regs.begin(), regs.end(), impl_->mapping->tab_input_registers);
}

ModbusServer::~ModbusServer() = default;

ConnectionCounts ModbusServer::counts() const {
  return {impl_->accepted.load(), impl_->timed_out.load(), impl_->evicted.load()};
}

void ModbusServer::Serve(const std::function<bool()>& stop) {
  Impl& s = *impl_;
  double next_tick_s = MonotonicNow_s();
  while (!stop()) {
    double now_s = MonotonicNow_s();
    if (now_s >= next_tick_s) {
      s.device.Tick(now_s);
      next_tick_s = std::max(next_tick_s + s.tick_s, now_s);
      if (!s.dropped && s.device.RunTime_s(now_s) >= s.faults.drop_after_s) {
        s.dropped = true;
        for (Client& c : s.clients) s.Close(c, now_s);
      }
    }
    for (Client& c : s.clients) {
      if (c.fd >= 0 && c.pending && now_s >= c.send_at_s) s.Reply(c, now_s);
    }
    s.CloseSilent(now_s);
    s.clients.erase(std::remove_if(s.clients.begin(), s.clients.end(),
                                   [](const Client& c) { return c.fd < 0; }),
                    s.clients.end());

    fd_set readable;
    fd_set writable;
    FD_ZERO(&readable);
    FD_ZERO(&writable);
    FD_SET(s.listen_fd, &readable);
    int max_fd = s.listen_fd;
    double wake_s = next_tick_s;
    for (const Client& c : s.clients) {
      FD_SET(c.fd, &readable);
      if (!c.outbox.empty()) FD_SET(c.fd, &writable);
      max_fd = std::max(max_fd, c.fd);
      if (c.pending) wake_s = std::min(wake_s, c.send_at_s);
    }
    const double wait_s = std::max(0.0, wake_s - MonotonicNow_s());
    timeval timeout{};
    timeout.tv_sec = static_cast<time_t>(wait_s);
    timeout.tv_usec = static_cast<suseconds_t>((wait_s - std::floor(wait_s)) * 1e6);
    const int ready = select(max_fd + 1, &readable, &writable, nullptr, &timeout);
    if (ready <= 0) continue;
    now_s = MonotonicNow_s();
    // the clients of this round's select, not those Accept adds
    const std::size_t polled = s.clients.size();
    if (FD_ISSET(s.listen_fd, &readable)) s.Accept(now_s);
    for (std::size_t i = 0; i < polled; ++i) {
      Client& c = s.clients[i];
      if (c.fd >= 0 && FD_ISSET(c.fd, &writable)) s.Flush(c, now_s);
      if (c.fd >= 0 && FD_ISSET(c.fd, &readable)) s.Receive(c, now_s);
    }
  }
}

}  // namespace pneumarm::emulator
