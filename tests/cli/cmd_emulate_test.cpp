// pneumarm emulate's command line: the help lists its flags and test hooks, and bad
// input is exit code 2 before anything listens. Serving the register map is tested in
// tests/io/device_emulator_test.cpp.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "../support/files.hpp"
#include "../support/run_command.hpp"

namespace {

using pneumarm::testing::RunPneumarm;

const std::string kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/mass_134_ppva.yaml";

TEST(EmulateCli, HelpListsTheFlagsAndTestHooks) {
  const auto r = RunPneumarm("emulate --help");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  for (const char* flag :
       {"--listen", "--watchdog-ms", "--report", "--exit-after", "--freeze-heartbeat-after",
        "--nan-after", "--reply-delay-ms", "--delay-after", "--drop-after", "--lockstep",
        "--no-realtime", "--priority", "--map-version"}) {
    EXPECT_NE(r.out.find(flag), std::string::npos) << flag;
  }
  EXPECT_NE(r.out.find("127.0.0.1:1502"), std::string::npos);  // loopback by default
}

TEST(EmulateCli, BadInputIsExitCode2) {
  EXPECT_EQ(RunPneumarm("emulate").exit_code, 2);  // no experiment
  EXPECT_EQ(RunPneumarm("emulate /nonexistent.yaml --exit-after 0.1").exit_code, 2);
  EXPECT_EQ(RunPneumarm("emulate " + kExperiment + " --map-version 70000").exit_code, 2);
  const auto listen = RunPneumarm("emulate " + kExperiment + " --listen nonsense --exit-after 0.1");
  EXPECT_EQ(listen.exit_code, 2);
  EXPECT_NE(listen.out.find("HOST:PORT"), std::string::npos) << listen.out;
}

// the library names EmulatorOptions' fields; the command line names the flags that set them
TEST(EmulateCli, ABadOptionIsNamedByItsFlagNotByTheLibrarysField) {
  const struct {
    std::string flags;
    std::string message;
    std::string field;
  } cases[] = {
      {"--watchdog-ms 0", "emulate: --watchdog-ms gives a watchdog timeout of 0 s",
       "watchdog_timeout_s"},
      {"--reply-delay-ms 70000", "emulate: --reply-delay-ms gives a reply delay of 70 s",
       "reply_delay_s"},
      {"--priority 0", "emulate: --priority 0: must be 1..99", ""},  // field and flag alike
      {"--nan-after -1", "emulate: --nan-after -1 s: must be >= 0 s", "nan_after_s"},
      {"--drop-after -2", "emulate: --drop-after -2 s: must be >= 0 s", "drop_after_s"},
      {"--listen 127.0.0.1:99999", "--listen \"127.0.0.1:99999\"", ""},
  };
  for (const auto& c : cases) {
    const auto r =
        RunPneumarm("emulate " + kExperiment + " --no-realtime --exit-after 0.1 " + c.flags);
    EXPECT_EQ(r.exit_code, 2) << c.flags << "\n" << r.out;
    EXPECT_NE(r.out.find(c.message), std::string::npos) << c.flags << "\n" << r.out;
    if (!c.field.empty()) {
      EXPECT_EQ(r.out.find(c.field), std::string::npos) << c.flags << "\n" << r.out;
    }
    EXPECT_EQ(r.out.find("listening"), std::string::npos) << c.flags << "\n" << r.out;
  }
}

TEST(EmulateCli, ReportReplacesAnEarlierReportButNotAnotherFile) {
  const auto dir = pneumarm::testing::FreshTempDir("emulate_cli_report_out");
  const auto theirs = dir / "notes.json";
  std::ofstream(theirs) << "{\"mine\": 1}\n";
  const std::string run = "emulate " + kExperiment + " --listen 127.0.0.1:0 --exit-after 0.05 --report ";
  const auto r = RunPneumarm(run + theirs.string());
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find("--report '" + theirs.string() + "'"), std::string::npos) << r.out;
  EXPECT_EQ(r.out.find("listening"), std::string::npos) << "refused after starting: " << r.out;
  EXPECT_EQ(pneumarm::testing::ReadText(theirs), "{\"mine\": 1}\n");
  const auto ours = dir / "report.json";
  ASSERT_EQ(RunPneumarm(run + ours.string() + " --no-realtime").exit_code, 0);
  const auto again = RunPneumarm(run + ours.string() + " --no-realtime");
  EXPECT_EQ(again.exit_code, 0) << again.out;
}

}  // namespace
