// pneumarm emulate as a separate process: mbpoll (an independent Modbus client) reads
// the documented registers and writes the valve command, which lasts as long as its
// connection; while another controller owns the outputs mbpoll may read, its write is
// refused; the unit's watchdog centres the valve when the heartbeat stops; listening
// beyond loopback warns; bad listen addresses are input errors; deploy connects and
// runs to the end beside sixteen idle and eight slow-loris connections.

#include "pneumarm/emulator/device_emulator.hpp"

#include <gtest/gtest.h>

#include <modbus/modbus.h>

#include <chrono>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <limits>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <sstream>
#include <thread>
#include <vector>

#include "../support/run_command.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/register_map.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "process_helpers.hpp"
#include "raw_client.hpp"

namespace pneumarm::emulator {
namespace {

// the register map and hardware-side names used here (io/hw)
using io::EncodeCommandFrame;
using io::HoldingRegisters;
using io::InputRegisters;
using io::kHoldingRegisterCount;
using io::kInputRegisterCount;
using io::kRegisterMapVersion;
using io::kStatusEnabled;
using io::kStatusWatchdogTrip;

using proc::Emulator;
using testing::FreshTempDir;
using testing::PneumarmProcess;
using testing::ReadText;

// runs mbpoll once against the emulator (`writes` written, if any); the values it
// prints, by reference
std::map<int, long> Mbpoll(int port, const std::string& args, const std::string& writes = "") {
  const std::string command = "mbpoll -m tcp -p " + std::to_string(port) + " -0 -1 -o 1 " + args +
                              " 127.0.0.1 " + writes + " 2>&1";
  const pneumarm::testing::CommandResult r = pneumarm::testing::RunCommand(command);
  const std::string& text = r.out;
  EXPECT_EQ(r.exit_code, 0) << command << "\n" << text;
  std::map<int, long> values;
  const std::regex line(R"(\[(\d+)\]:\s+(-?\d+))");
  for (std::sregex_iterator it(text.begin(), text.end(), line), end; it != end; ++it) {
    values[std::stoi((*it)[1])] = std::stol((*it)[2]);
  }
  return values;
}

TEST(DeviceEmulator, MbpollReadsTheDocumentedInputRegisters) {
  const auto dir = FreshTempDir("io-emulate-read");
  Emulator emu(dir, {});
  // int32 fields, high word first: y [um], p_a [Pa], p_b [Pa], q3 [um], q4 [urad]
  auto v = Mbpoll(emu.port(), "-t 3:int -B -r 0 -c 5");
  ASSERT_EQ(v.size(), 5u);
  EXPECT_NEAR(v[0], 130000, 20);    // the experiment starts at y = 0.13 m
  EXPECT_NEAR(v[2], 385750, 2000);  // both chambers at the initial pressure
  EXPECT_NEAR(v[4], 385750, 2000);
  EXPECT_EQ(v[6], 0);        // q3 = 0 m
  EXPECT_EQ(v[8], 2817000);  // q4 = 2.817 rad (Table 2)
  v = Mbpoll(emu.port(), "-t 3 -r 10 -c 4");
  EXPECT_EQ(v[10], 0);  // status: not enabled, no faults
  EXPECT_EQ(v[12], 0);  // valve at 0 mV
  EXPECT_EQ(v[13], kRegisterMapVersion);
  const long heartbeat = v[11];
  v = Mbpoll(emu.port(), "-t 3 -r 11 -c 1");
  EXPECT_NE(v[11], heartbeat);  // every sample counts
  EXPECT_EQ(emu.Stop(), 0);
}

// true once the emulator's status register has `bits`, read by mbpoll until a generous
// deadline: the unit's clock acts on its own, the test waits for the condition
bool StatusEventually(int port, int bits) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::seconds(30);
  while (std::chrono::steady_clock::now() < until) {
    if ((Mbpoll(port, "-t 3 -r 10 -c 1")[10] & bits) == bits) return true;
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
  }
  return false;
}

TEST(DeviceEmulator, MbpollWritesTheValveAndTheUnitsWatchdogCentresIt) {
  const auto dir = FreshTempDir("io-emulate-write");
  Emulator emu(dir, {"--watchdog-ms", "1000"});
  // mbpoll writes and leaves: the outputs go with the connection that enabled them
  Mbpoll(emu.port(), "-t 4 -r 0", "1500 1 1");
  auto v = Mbpoll(emu.port(), "-t 3 -r 10 -c 3");
  EXPECT_EQ(v[10], 0);  // not enabled any more
  EXPECT_EQ(v[12], 0);  // valve centred
  // a controller that keeps its connection: valve 1.5 V, heartbeat 1, enable
  modbus_t* controller = modbus_new_tcp("127.0.0.1", emu.port());
  modbus_set_response_timeout(controller, 5, 0);
  ASSERT_EQ(modbus_connect(controller), 0);
  HoldingRegisters command{};
  EncodeCommandFrame({1.5, 1, true}, command);
  ASSERT_EQ(modbus_write_registers(controller, 0, kHoldingRegisterCount, command.data()),
            kHoldingRegisterCount);
  v = Mbpoll(emu.port(), "-t 3 -r 10 -c 3");  // another client may read
  EXPECT_EQ(v[10], kStatusEnabled);
  EXPECT_EQ(v[12], 1500);
  // but not write: mbpoll's write is refused (exception 06, server device busy)
  const auto refused = pneumarm::testing::RunCommand(
      "mbpoll -m tcp -p " + std::to_string(emu.port()) + " -0 -1 -o 1 -t 4 -r 0 127.0.0.1 2500 2>&1");
  EXPECT_NE(refused.exit_code, 0) << refused.out;
  EXPECT_NE(refused.out.find("busy"), std::string::npos) << refused.out;
  // no more heartbeats: after 1 s the unit centres the valve and says so
  EXPECT_TRUE(StatusEventually(emu.port(), kStatusEnabled | kStatusWatchdogTrip));
  v = Mbpoll(emu.port(), "-t 3 -r 10 -c 3");
  EXPECT_EQ(v[12], 0);
  modbus_close(controller);
  modbus_free(controller);
  EXPECT_EQ(emu.Stop(), 0);
  const auto report = nlohmann::json::parse(ReadText(emu.report()));
  EXPECT_TRUE(report["run_started"].get<bool>());
  EXPECT_DOUBLE_EQ(report["last_command_v"].get<double>(), 1.5);
  EXPECT_DOUBLE_EQ(report["applied_v"].get<double>(), 0.0);
  EXPECT_EQ(report["refused_writes"].get<long>(), 1);
  EXPECT_TRUE(report["watchdog_tripped"].get<bool>());
  // never before its timeout (when after it depends on this machine's scheduling; the
  // exact trip is DeviceModelTest's, on a clock the test sets)
  EXPECT_GE(report["watchdog_trip_run_s"].get<double>(), 1.0);
}

TEST(DeviceEmulator, ListeningBeyondLoopbackWarnsThatModbusHasNoAuthentication) {
  const auto dir = FreshTempDir("io-emulate-open");
  for (const std::string listen : {"0.0.0.0:0", "127.0.0.1:0"}) {
    PneumarmProcess child({"emulate", proc::kVariablePpva, "--listen", listen, "--exit-after", "0.2",
                 "--no-realtime"},
                dir, "open");
    EXPECT_EQ(child.Wait(60.0), 0) << child.err();
    const bool warned = child.err().find("no authentication") != std::string::npos;
    EXPECT_EQ(warned, listen[0] == '0') << listen << ": " << child.err();
    if (warned) {
      EXPECT_NE(child.err().find("dedicated network"), std::string::npos);
    }
  }
}

TEST(DeviceEmulator, BadListenAddressesAndReportPathsAreInputErrors) {
  const auto dir = FreshTempDir("io-emulate-bad");
  for (const std::string listen : {"localhost", "127.0.0.1:99999", "256.1.1.1:1502"}) {
    PneumarmProcess child({"emulate", proc::kVariablePpva, "--listen", listen, "--exit-after", "5"}, dir,
                "bad");
    EXPECT_EQ(child.Wait(30.0), 2) << listen << ": " << child.err();
    EXPECT_NE(child.err().find("--listen"), std::string::npos) << child.err();
  }
  // an idle timeout that would cut off a monitor polling once a second, or none at all
  for (const std::string timeout : {"0.5", "0", "-1", "nan"}) {
    PneumarmProcess child({"emulate", proc::kVariablePpva, "--listen", "127.0.0.1:0",
                           "--idle-timeout", timeout, "--exit-after", "5"},
                          dir, "idle");
    EXPECT_EQ(child.Wait(30.0), 2) << timeout << ": " << child.err();
    EXPECT_NE(child.err().find("--idle-timeout"), std::string::npos) << child.err();
    EXPECT_EQ(child.out().find("listening"), std::string::npos) << child.out();
  }
  // a report that cannot be written: refused before listening, not after the run
  PneumarmProcess child({"emulate", proc::kVariablePpva, "--listen", "127.0.0.1:0", "--report",
               "/proc/no-such-folder/report.json", "--exit-after", "5"},
              dir, "report");
  EXPECT_EQ(child.Wait(30.0), 2) << child.err();
  EXPECT_NE(child.err().find("/proc/no-such-folder/report.json"), std::string::npos) << child.err();
  EXPECT_EQ(child.out().find("listening"), std::string::npos) << child.out();
  // --timing replaces only its own kind of file, and not the report
  const auto mine = dir / "notes.csv";
  std::ofstream(mine) << "t,my data\n1,2\n";
  PneumarmProcess user_file({"emulate", proc::kVariablePpva, "--listen", "127.0.0.1:0", "--timing",
                   mine.string(), "--exit-after", "5"},
                  dir, "timing");
  EXPECT_EQ(user_file.Wait(30.0), 2) << user_file.err();
  EXPECT_NE(user_file.err().find("--timing"), std::string::npos) << user_file.err();
  EXPECT_EQ(ReadText(mine), "t,my data\n1,2\n");
  const auto both = dir / "both";
  PneumarmProcess same({"emulate", proc::kVariablePpva, "--listen", "127.0.0.1:0", "--report",
              both.string(), "--timing", both.string(), "--exit-after", "5"},
             dir, "same");
  EXPECT_EQ(same.Wait(30.0), 2) << same.err();
  EXPECT_NE(same.err().find("--timing '" + both.string() + "': is the report's file as well"),
            std::string::npos)
      << same.err();
  EXPECT_FALSE(std::filesystem::exists(both));
}

TEST(ExchangeTimingCsv, ReadsBackBitForBitAndRefusesWhatItDidNotWrite) {
  const std::vector<ExchangeTiming> written = {
      {std::numeric_limits<double>::quiet_NaN(), 0.1}, {0.1 + 0.2, 1.0 / 3.0}, {2.5e-300, 7.0}};
  const std::vector<ExchangeTiming> read =
      ParseExchangeTimingCsv(ExchangeTimingCsv(written), "timing.csv");
  ASSERT_EQ(read.size(), written.size());
  EXPECT_TRUE(std::isnan(read[0].read_run_s));
  for (std::size_t i = 0; i < read.size(); ++i) {
    if (i > 0) {
      EXPECT_EQ(read[i].read_run_s, written[i].read_run_s) << i;  // exact
    }
    EXPECT_EQ(read[i].write_run_s, written[i].write_run_s) << i;
  }
  EXPECT_TRUE(ParseExchangeTimingCsv(ExchangeTimingCsv({}), "t.csv").empty());
  const std::string head = std::string(kExchangeTimingHeader) + "\n";
  for (const auto& [text, where] : std::vector<std::pair<std::string, std::string>>{
           {"", "line 1: empty"},
           {"t,u\n0,1,2\n", "line 1: expected the header"},
           {head + "1,0.1,0.2\n", "line 2: expected exchange 0"},
           {head + "0,0.1\n", "line 2: expected three fields"},
           {head + "0,0.1,0.2,0.3\n", "line 2: expected three fields"},
           {head + "0,0.1,abc\n", "line 2: 'abc' is not a run time"},
           {head + "0,0.1,\n", "line 2: '' is not a run time"},
           {head + "0,0.1,0.2\n1,nan,0.3\n", "line 3: 'nan' is not a run time"}}) {
    try {
      ParseExchangeTimingCsv(text, "timing.csv");
      ADD_FAILURE() << "accepted: " << text;
    } catch (const InputError& e) {
      EXPECT_EQ(std::string(e.what()).rfind("timing.csv: " + where, 0), 0u) << e.what();
    }
  }
}

TEST(DeviceEmulator, TimingRecordsEachExchangeOfTheRunInRunTime) {
  // a controller enables the outputs, reads, writes, then writes again without a read:
  // the enabling write starts the run, the other two are its exchanges
  const auto dir = FreshTempDir("io-emulate-timing");
  const auto timing = dir / "timing.csv";
  Emulator emu(dir, {"--watchdog-ms", "60000", "--timing", timing.string()});
  modbus_t* controller = modbus_new_tcp("127.0.0.1", emu.port());
  modbus_set_response_timeout(controller, 5, 0);
  ASSERT_EQ(modbus_connect(controller), 0);
  std::uint16_t heartbeat = 0;
  for (const double valve_v : {0.0, 0.1, 0.2}) {
    if (valve_v == 0.2) {
      InputRegisters inputs{};
      ASSERT_EQ(modbus_read_input_registers(controller, 0, kInputRegisterCount, inputs.data()),
                kInputRegisterCount);
    }
    HoldingRegisters command{};
    EncodeCommandFrame({valve_v, ++heartbeat, true}, command);
    ASSERT_EQ(modbus_write_registers(controller, 0, kHoldingRegisterCount, command.data()),
              kHoldingRegisterCount);
  }
  modbus_close(controller);  // the outputs go with the connection: no write, no exchange
  modbus_free(controller);
  EXPECT_EQ(emu.Stop(), 0);
  const std::vector<ExchangeTiming> rows = ReadExchangeTimingCsv(timing);
  ASSERT_EQ(rows.size(), 2u) << ReadText(timing);
  EXPECT_TRUE(std::isnan(rows[0].read_run_s));  // the first command had no read before it
  // run time goes on from the enabling write, and the sample comes before its command
  EXPECT_GT(rows[0].write_run_s, 0.0);
  EXPECT_GE(rows[1].read_run_s, rows[0].write_run_s);
  EXPECT_GE(rows[1].write_run_s, rows[1].read_run_s);
  const auto report = nlohmann::json::parse(ReadText(emu.report()));
  EXPECT_EQ(report["exchanges_recorded"].get<long>(), 2);
  EXPECT_EQ(report["exchanges_dropped"].get<long>(), 0);
}

TEST(DeviceEmulator, DeployRunsToTheEndBesideSixteenIdleAndEightSlowLorisConnections) {
  // sixteen connections that never send a byte and eight that send one a second of a
  // request they never complete hold more than every slot before deploy connects. With
  // the former policy (the 17th connection closed at once) deploy failed with exit 4;
  // now its connection takes the slot of the oldest idle one and, once it has enabled
  // the outputs, its slot is never taken. No idle timeout (600 s): the slots' policy
  // alone lets it in; in lockstep, deploy unpaced: the verdict depends on no timing
  const auto dir = FreshTempDir("io-emulate-crowd");
  Emulator emu(dir, {"--lockstep", "--idle-timeout", "600"});
  std::vector<std::unique_ptr<RawClient>> idle;
  std::vector<std::unique_ptr<RawClient>> loris;
  for (int k = 0; k < 16; ++k) {
    idle.push_back(std::make_unique<RawClient>(emu.port(), 5.0));
    ASSERT_TRUE(idle.back()->connected());
  }
  for (int k = 0; k < 8; ++k) {
    loris.push_back(std::make_unique<RawClient>(emu.port(), 5.0));
    ASSERT_TRUE(loris.back()->connected());
  }
  const SlowLoris sending(loris, 1.0);
  constexpr double kDuration_s = 3.0;
  constexpr double kPeriod_s = 1.8e-3;
  PneumarmProcess deploy({"deploy", "--plant", emu.url(), "--experiment", proc::kVariablePpva,
                          "--out", (dir / "out").string(), "--duration",
                          std::to_string(kDuration_s), "--unpaced", "--timeout-ms", "2000",
                          "--stale-ms", "2000"},
                         dir, "deploy");
  ASSERT_EQ(deploy.Wait(120.0), 0) << deploy.err();
  const auto rows = io::ReadLogCsv(dir / "out" / "log.csv");
  EXPECT_EQ(rows.size(), std::size_t(std::lround(kDuration_s / kPeriod_s)) + 1);
  // 24 + deploy's connection in 16 slots: nine of the crowd made room, the oldest idle
  // ones (none of them had completed a request); no slow-loris client among them
  EXPECT_EQ(ClosedByServer(idle), 9);
  EXPECT_EQ(ClosedByServer(loris), 0);
  EXPECT_EQ(emu.Stop(), 0);
  const auto report = nlohmann::json::parse(ReadText(emu.report()));
  // the run went to the end: every period's command, and the safe one after it
  EXPECT_EQ(report["writes"].get<long>(), static_cast<long>(rows.size()) + 2);
  EXPECT_EQ(report["last_command_v"].get<double>(), 0.0);
  EXPECT_EQ(report["connections_evicted"].get<long>(), 9);
  EXPECT_EQ(report["connections_timed_out"].get<long>(), 0);
}

}  // namespace
}  // namespace pneumarm::emulator
