// Stop reasons and the exit codes of `pneumarm deploy`: every reason has the exit code
// docs/io.md's table gives its name, and the names written to rt.json are unique.

#include "pneumarm/io/hw/safe_stop.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <map>
#include <regex>
#include <set>
#include <string>

namespace pneumarm::io {
namespace {

// every reason, in declaration order
const SafeStopReason kReasons[] = {SafeStopReason::kCompleted,         SafeStopReason::kBadInput,
                                   SafeStopReason::kCommandOutOfRange, SafeStopReason::kSignal,
                                   SafeStopReason::kConnectionLost,    SafeStopReason::kTimeout,
                                   SafeStopReason::kStaleData,         SafeStopReason::kOverruns,
                                   SafeStopReason::kSoftLimit,         SafeStopReason::kInvalidData,
                                   SafeStopReason::kDeviceFault};

// stop_reason -> exit code, from the table "| Exit | `stop_reason` | Cause |" of docs/io.md
std::map<std::string, int> DocumentedExitCodes() {
  std::ifstream in(PNEUMARM_SOURCE_DIR "/docs/io.md");
  std::map<std::string, int> codes;
  const std::regex row(R"(^\| (\d+) \| ([^|]*)\|)");
  const std::regex name("`([a-z_]+)`");
  std::string line;
  bool in_table = false;
  while (std::getline(in, line)) {
    if (line.rfind("| Exit | `stop_reason`", 0) == 0) in_table = true;
    if (!in_table) continue;
    if (line.empty()) break;
    std::smatch m;
    if (!std::regex_search(line, m, row)) continue;
    const int code = std::stoi(m[1]);
    const std::string names = m[2];
    for (auto it = std::sregex_iterator(names.begin(), names.end(), name);
         it != std::sregex_iterator(); ++it) {
      codes[(*it)[1]] = code;
    }
  }
  return codes;
}

TEST(SafeStop, EveryReasonHasTheExitCodeOfDocsTable) {
  const std::map<std::string, int> documented = DocumentedExitCodes();
  ASSERT_EQ(documented.size(), std::size(kReasons)) << "docs/io.md's table lists every reason";
  for (SafeStopReason r : kReasons) {
    const std::string name = SafeStopName(r);
    ASSERT_EQ(documented.count(name), 1u) << name << " is not in docs/io.md";
    EXPECT_EQ(SafeStopExitCode(r), documented.at(name)) << name;
  }
}

TEST(SafeStop, NamesAreUniqueSnakeCaseAndOnlyCompletedExitsZero) {
  std::set<std::string> names;
  const std::regex snake_case("[a-z]+(_[a-z]+)*");
  for (SafeStopReason r : kReasons) {
    const std::string name = SafeStopName(r);
    EXPECT_TRUE(std::regex_match(name, snake_case)) << name;
    EXPECT_NE(name, "unknown");
    names.insert(name);
    // exit 1 is the internal error, never a stop reason
    EXPECT_NE(SafeStopExitCode(r), 1) << name;
    EXPECT_EQ(SafeStopExitCode(r) == 0, r == SafeStopReason::kCompleted) << name;
  }
  EXPECT_EQ(names.size(), std::size(kReasons));
  // bad input is the CLI's usual exit code 2
  EXPECT_EQ(SafeStopExitCode(SafeStopReason::kBadInput), 2);
}

}  // namespace
}  // namespace pneumarm::io
