// Log signals for identification: read by column name from a run log or a plain CSV;
// each kind of unusable log is one InputError that says what is wrong.

#include "pneumarm/identify/log_signals.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <string>

#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::identify {
namespace {

std::string TempPath(const std::string& stem) {
  const std::string name = ::testing::UnitTest::GetInstance()->current_test_info()->name();
  return ::testing::TempDir() + "/log_signals_" + name + "_" + stem + ".csv";
}

// a 4 s log at 1.8 ms: a 1 Hz sine command and a position that follows it
std::string WriteCsv(const std::string& stem, const std::string& header,
                     const std::function<std::string(int, double)>& row, int rows = 2223) {
  const std::string path = TempPath(stem);
  std::ofstream out(path);
  out << header << "\n";
  for (int k = 0; k < rows; ++k) out << row(k, k * 1.8e-3) << "\n";
  return path;
}

std::string Good(int, double t) {
  return std::to_string(t) + "," + std::to_string(0.5 * std::sin(6.283 * t)) + "," +
         std::to_string(0.225 + 0.01 * std::sin(6.283 * t - 1.0));
}

std::string ErrorOf(const std::string& path, const SignalRequirements& req = {}) {
  try {
    LogSignals s = ReadLogSignals(path);
    CheckLogSignals(s, req);
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "expected an InputError for " << path;
  return "";
}

TEST(LogSignals, ReadsARunLogByColumnName) {
  std::vector<io::LogRow> rows(600);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    rows[k].t_s = k * 0.005;
    rows[k].u_v = 0.3 * std::sin(k * 0.05);
    rows[k].y_m = 0.2 + 1e-3 * std::cos(k * 0.05);
    rows[k].p1_pa = 3.8e5 + k;
    rows[k].p2_pa = 3.9e5 - k;
    rows[k].me_steiner_kg = 134.0 + 1e-3 * static_cast<double>(k);
  }
  const std::string path = TempPath("run");
  io::WriteLogCsv(path, rows);
  LogSignals s = ReadLogSignals(path);
  CheckLogSignals(s, {});
  ASSERT_EQ(s.t_s.size(), 600u);
  EXPECT_DOUBLE_EQ(s.u_v[10], rows[10].u_v);
  EXPECT_DOUBLE_EQ(s.y_m[599], rows[599].y_m);
  ASSERT_EQ(s.p2_pa.size(), 600u);
  EXPECT_DOUBLE_EQ(s.p2_pa[3], 3.9e5 - 3);
  ASSERT_EQ(s.mass_kg.size(), 600u);
  EXPECT_NEAR(s.mass_kg[100], 134.1, 1e-9);
  EXPECT_NEAR(s.period_s, 0.005, 1e-12);
}

TEST(LogSignals, PressuresAreOptionalAndColumnsMayComeInAnyOrder) {
  LogSignals s = ReadLogSignals(WriteCsv("order", "y,extra,u,t", [](int k, double t) {
    return std::to_string(0.225 + 0.01 * std::sin(t)) + ",7," + std::to_string(k % 50 < 25 ? 0.2 : -0.2) + "," +
           std::to_string(t);
  }));
  CheckLogSignals(s, {});
  EXPECT_TRUE(s.p1_pa.empty());
  EXPECT_TRUE(s.mass_kg.empty());
  EXPECT_NEAR(s.t_s[100], 0.18, 1e-9);
  EXPECT_DOUBLE_EQ(s.u_v[30], -0.2);
}

TEST(LogSignals, MissingColumnIsNamed) {
  const std::string msg = ErrorOf(WriteCsv("missing", "t,y,p1", [](int, double t) {
    return std::to_string(t) + ",0.2,3e5";
  }));
  EXPECT_NE(msg.find("'u'"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 1"), std::string::npos) << msg;
}

TEST(LogSignals, BadCellNamesLineAndColumn) {
  const std::string msg = ErrorOf(WriteCsv("cell", "t,u,y", [](int k, double t) {
    return k == 40 ? std::to_string(t) + ",nan,0.2" : Good(k, t);
  }));
  EXPECT_NE(msg.find("line 42"), std::string::npos) << msg;
  EXPECT_NE(msg.find("'u'"), std::string::npos) << msg;
}

TEST(LogSignals, TooShort) {
  const std::string msg = ErrorOf(WriteCsv("short", "t,u,y", Good, 300));
  EXPECT_NE(msg.find("too short"), std::string::npos) << msg;
  SignalRequirements req;
  req.min_samples = 100;
  const std::string brief = ErrorOf(WriteCsv("brief", "t,u,y", Good, 900), req);
  EXPECT_NE(brief.find("too short: 1.6182 s"), std::string::npos) << brief;  // 899 x 1.8 ms
  // 1.9998 s against the 2 s needed: the digits that show the difference
  const std::string almost = ErrorOf(
      WriteCsv("almost", "t,u,y", [](int k, double) { return Good(k, k * 2e-4); }, 10000));
  EXPECT_NE(almost.find("too short: 1.9998 s"), std::string::npos) << almost;
  EXPECT_NE(almost.find("needs 2 s"), std::string::npos) << almost;
}

TEST(LogSignals, NonUniformTimeNamesTheLine) {
  const std::string msg = ErrorOf(WriteCsv("jitter", "t,u,y", [](int k, double t) {
    return Good(k, k >= 1000 ? t + 0.5e-3 : t);
  }));
  EXPECT_NE(msg.find("non-uniform time"), std::string::npos) << msg;
  EXPECT_NE(msg.find("line 1002"), std::string::npos) << msg;
  const std::string back = ErrorOf(WriteCsv("back", "t,u,y", [](int k, double t) {
    return Good(k, k == 700 ? 0.0 : t);
  }));
  EXPECT_NE(back.find("does not increase"), std::string::npos) << back;
}

TEST(LogSignals, SaturatedThroughout) {
  const std::string msg = ErrorOf(WriteCsv("saturated", "t,u,y", [](int k, double t) {
    return std::to_string(t) + "," + (k % 100 < 90 ? "5" : "-5") + "," + std::to_string(0.2 + t * 1e-3);
  }));
  EXPECT_NE(msg.find("saturated"), std::string::npos) << msg;
}

TEST(LogSignals, NoExcitation) {
  const std::string flat = ErrorOf(WriteCsv("flat", "t,u,y", [](int, double t) {
    return std::to_string(t) + ",0.3," + std::to_string(0.2 + 0.01 * t);
  }));
  EXPECT_NE(flat.find("no excitation: the valve command"), std::string::npos) << flat;
  const std::string still = ErrorOf(WriteCsv("still", "t,u,y", [](int k, double t) {
    return std::to_string(t) + "," + (k % 20 < 10 ? "0.1" : "-0.1") + ",0.225";
  }));
  EXPECT_NE(still.find("the piston moved"), std::string::npos) << still;
}

TEST(LogSignals, MissingFile) {
  EXPECT_NE(ErrorOf("/nonexistent/log.csv").find("/nonexistent/log.csv"), std::string::npos);
}

}  // namespace
}  // namespace pneumarm::identify
