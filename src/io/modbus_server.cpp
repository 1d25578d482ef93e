#include "pneumarm/io/modbus_server.hpp"

#include <arpa/inet.h>
#include <modbus.h>
#include <netinet/in.h>
#include <sys/select.h>
#include <sys/socket.h>
#include <unistd.h>

#include <algorithm>
#include <array>
#include <cerrno>
#include <cmath>
#include <cstring>
#include <ctime>
#include <vector>

#include "pneumarm/config/input_error.hpp"

namespace pneumarm::io {

double MonotonicNow_s() noexcept {
  timespec ts{};
  clock_gettime(CLOCK_MONOTONIC, &ts);
  return static_cast<double>(ts.tv_sec) + 1e-9 * static_cast<double>(ts.tv_nsec);
}

namespace {

// one client connection and the reply it waits for, if delayed
struct Client {
  int fd = -1;
  bool pending = false;
  double send_at_s = 0.0;
  int query_length = 0;
  std::array<std::uint8_t, MODBUS_TCP_MAX_ADU_LENGTH> query{};
};

std::uint16_t Word(const std::uint8_t* bytes) {
  return static_cast<std::uint16_t>((bytes[0] << 8) | bytes[1]);
}

}  // namespace

struct ModbusServer::Impl {
  RegisterDevice& device;
  ServerFaults faults;
  double tick_s;
  modbus_t* ctx = nullptr;
  modbus_mapping_t* mapping = nullptr;
  int listen_fd = -1;
  int header_length = 0;
  bool dropped = false;
  std::vector<Client> clients;

  Impl(RegisterDevice& d, const ServerFaults& f, double tick)
      : device(d), faults(f), tick_s(tick) {}

  ~Impl() {
    for (Client& c : clients) close(c.fd);
    if (listen_fd >= 0) close(listen_fd);
    if (mapping != nullptr) modbus_mapping_free(mapping);
    if (ctx != nullptr) modbus_free(ctx);
  }

  HoldingRegisters Holding() const {
    HoldingRegisters regs{};
    std::copy(mapping->tab_registers, mapping->tab_registers + kHoldingRegisterCount, regs.begin());
    return regs;
  }

  // applies the registers of a write request (0x06, 0x10) to the device now
  void ApplyWrite(const std::uint8_t* q, int length, double now_s) {
    const int h = header_length;
    if (length < h + 5) return;
    const int function = q[h];
    const int address = Word(q + h + 1);
    HoldingRegisters regs = Holding();
    if (function == MODBUS_FC_WRITE_SINGLE_REGISTER) {
      if (address >= kHoldingRegisterCount) return;
      regs[address] = Word(q + h + 3);
    } else if (function == MODBUS_FC_WRITE_MULTIPLE_REGISTERS) {
      const int count = Word(q + h + 3);
      if (address + count > kHoldingRegisterCount || length < h + 6 + 2 * count) return;
      for (int i = 0; i < count; ++i) regs[address + i] = Word(q + h + 6 + 2 * i);
    } else {
      return;
    }
    std::copy(regs.begin(), regs.end(), mapping->tab_registers);
    device.WriteHolding(now_s, regs);
  }

  // what a request does when it arrives: reads sample the device, writes reach it
  void OnArrival(const std::uint8_t* q, int length, double now_s) {
    const int function = q[header_length];
    if (function == MODBUS_FC_READ_INPUT_REGISTERS) {
      InputRegisters regs{};
      device.ReadInputs(now_s, regs);
      std::copy(regs.begin(), regs.end(), mapping->tab_input_registers);
    } else {
      ApplyWrite(q, length, now_s);
    }
  }

  void Close(Client& c) {
    close(c.fd);
    c.fd = -1;
  }

  void Reply(Client& c) {
    c.pending = false;
    modbus_set_socket(ctx, c.fd);
    if (modbus_reply(ctx, c.query.data(), c.query_length, mapping) < 0) Close(c);
  }

  void Receive(Client& c, double now_s) {
    modbus_set_socket(ctx, c.fd);
    std::array<std::uint8_t, MODBUS_TCP_MAX_ADU_LENGTH> query{};
    const int length = modbus_receive(ctx, query.data());
    if (length < 0) {
      Close(c);
      return;
    }
    if (length == 0) return;
    // a request supersedes the late reply its client gave up waiting for
    c.pending = false;
    OnArrival(query.data(), length, now_s);
    std::copy(query.begin(), query.begin() + length, c.query.begin());
    c.query_length = length;
    const double run_s = device.RunTime_s(now_s);
    if (faults.reply_delay_s > 0.0 && run_s >= faults.delay_after_s) {
      c.pending = true;
      c.send_at_s = now_s + faults.reply_delay_s;
    } else {
      Reply(c);
    }
  }

  void Accept() {
    const int fd = accept(listen_fd, nullptr, nullptr);
    if (fd < 0) return;
    Client c;
    c.fd = fd;
    clients.push_back(c);
  }
};

ModbusServer::ModbusServer(const std::string& host, int port, RegisterDevice& device,
                           const ServerFaults& faults, double tick_s)
    : impl_(std::make_unique<Impl>(device, faults, tick_s)) {
  const std::string where = host + ":" + std::to_string(port);
  const std::string service = std::to_string(port);
  impl_->ctx = modbus_new_tcp_pi(host.c_str(), service.c_str());
  impl_->mapping = modbus_mapping_new(0, 0, kHoldingRegisterCount, kInputRegisterCount);
  if (impl_->ctx == nullptr || impl_->mapping == nullptr) {
    throw InputError("--listen " + where + ": " + modbus_strerror(errno));
  }
  impl_->header_length = modbus_get_header_length(impl_->ctx);
  impl_->listen_fd = modbus_tcp_pi_listen(impl_->ctx, 4);
  if (impl_->listen_fd < 0) {
    throw InputError("--listen " + where + ": cannot listen: " + modbus_strerror(errno));
  }
  sockaddr_storage addr{};
  socklen_t len = sizeof(addr);
  getsockname(impl_->listen_fd, reinterpret_cast<sockaddr*>(&addr), &len);
  port_ = addr.ss_family == AF_INET6 ? ntohs(reinterpret_cast<sockaddr_in6*>(&addr)->sin6_port)
                                     : ntohs(reinterpret_cast<sockaddr_in*>(&addr)->sin_port);
  InputRegisters regs{};
  device.ReadInputs(MonotonicNow_s(), regs);
  std::copy(regs.begin(), regs.end(), impl_->mapping->tab_input_registers);
}

ModbusServer::~ModbusServer() = default;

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
        for (Client& c : s.clients) s.Close(c);
      }
    }
    for (Client& c : s.clients) {
      if (c.fd >= 0 && c.pending && now_s >= c.send_at_s) s.Reply(c);
    }
    s.clients.erase(std::remove_if(s.clients.begin(), s.clients.end(),
                                   [](const Client& c) { return c.fd < 0; }),
                    s.clients.end());

    fd_set readable;
    FD_ZERO(&readable);
    FD_SET(s.listen_fd, &readable);
    int max_fd = s.listen_fd;
    double wake_s = next_tick_s;
    for (const Client& c : s.clients) {
      FD_SET(c.fd, &readable);
      max_fd = std::max(max_fd, c.fd);
      if (c.pending) wake_s = std::min(wake_s, c.send_at_s);
    }
    const double wait_s = std::max(0.0, wake_s - MonotonicNow_s());
    timeval timeout{};
    timeout.tv_sec = static_cast<time_t>(wait_s);
    timeout.tv_usec = static_cast<suseconds_t>((wait_s - std::floor(wait_s)) * 1e6);
    const int ready = select(max_fd + 1, &readable, nullptr, nullptr, &timeout);
    if (ready <= 0) continue;
    now_s = MonotonicNow_s();
    if (FD_ISSET(s.listen_fd, &readable)) s.Accept();
    for (Client& c : s.clients) {
      if (c.fd >= 0 && FD_ISSET(c.fd, &readable)) s.Receive(c, now_s);
    }
  }
}

}  // namespace pneumarm::io
