// The run log: its documented columns, the exact round trip of WriteLogCsv and
// ReadLogCsv (17 significant digits), the atomic write, and malformed files refused
// with the file and line named.

#include "pneumarm/io/hw/run_log.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <limits>
#include <random>
#include <string>
#include <vector>

#include "../../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::io {
namespace {

using testing::ReadText;

std::filesystem::path Temp(const std::string& name) {
  return std::filesystem::path(::testing::TempDir()) / name;
}

// the fields of a row in column order, read through its members one by one
std::vector<double> Values(const LogRow& r) {
  return {r.t_s,           r.y_d_m,    r.y_m,           r.e_m,          r.u_v,
          r.p1_pa,         r.p2_pa,    r.me_steiner_kg, r.me_external_kg, r.q3_m,
          r.q3_d_m,        r.q4_rad,   r.q4_d_rad,      r.kp_v_per_m,   r.kv_v_s_per_m,
          r.ka_v_s2_per_m, r.y_true_m, r.q2_m,          r.q5_rad};
}

// rows whose every field is a distinct, awkward double (seeded)
std::vector<LogRow> AwkwardRows() {
  std::mt19937_64 rng(42);
  std::uniform_real_distribution<double> uniform(-1.0, 1.0);
  std::vector<LogRow> rows(5);
  for (std::size_t k = 0; k < rows.size(); ++k) {
    LogRow& r = rows[k];
    double* fields[] = {&r.t_s,          &r.y_d_m,      &r.y_m,          &r.e_m,
                        &r.u_v,          &r.p1_pa,      &r.p2_pa,        &r.me_steiner_kg,
                        &r.me_external_kg, &r.q3_m,       &r.q3_d_m,       &r.q4_rad,
                        &r.q4_d_rad,     &r.kp_v_per_m, &r.kv_v_s_per_m, &r.ka_v_s2_per_m,
                        &r.y_true_m,     &r.q2_m,       &r.q5_rad};
    int i = 0;
    for (double* f : fields) *f = uniform(rng) * std::pow(10.0, (i++ % 13) - 6);
  }
  rows[1].p1_pa = 4.123456789012345e5;
  rows[2].u_v = -0.0;
  rows[3].e_m = std::numeric_limits<double>::denorm_min();
  rows[4].kp_v_per_m = 1.0 / 3.0;
  return rows;
}

TEST(RunLog, ColumnsAreTheDocumentedOnesInOrder) {
  // README: t, y_d, y, e, u, p1, p2, mE_steiner, mE_mujoco, q3, q3_d, q4, q4_d, kp, kv,
  // ka, then y_true, q2, q5
  const std::vector<std::string> documented = {
      "t",    "y_d", "y",    "e",  "u",  "p1", "p2",     "mE_steiner", "mE_mujoco", "q3",
      "q3_d", "q4",  "q4_d", "kp", "kv", "ka", "y_true", "q2",         "q5"};
  EXPECT_EQ(LogColumns(), documented);
  const std::filesystem::path file = Temp("run_log_header.csv");
  WriteLogCsv(file, {});
  EXPECT_EQ(ReadText(file),
            "t,y_d,y,e,u,p1,p2,mE_steiner,mE_mujoco,q3,q3_d,q4,q4_d,kp,kv,ka,y_true,q2,q5\n");
}

TEST(RunLog, FormatLogRowWritesTheFieldsInColumnOrder) {
  LogRow row;
  row.t_s = 1.0;
  row.y_d_m = 2.0;
  row.q5_rad = 19.0;
  row.kp_v_per_m = 14.0;
  // the plant's truth is unknown (nan) unless a simulated plant gave it
  EXPECT_EQ(FormatLogRow(row), "1,2,0,0,0,0,0,0,0,0,0,0,0,14,0,0,nan,nan,19");
}

TEST(RunLog, LogFieldsGiveEachColumnItsOwnField) {
  ASSERT_EQ(LogFields().size(), LogColumns().size());
  LogRow row;
  for (std::size_t i = 0; i < LogFields().size(); ++i) row.*LogFields()[i] = static_cast<double>(i);
  EXPECT_EQ(FormatLogRow(row), "0,1,2,3,4,5,6,7,8,9,10,11,12,13,14,15,16,17,18");
  EXPECT_EQ(row.*LogFields()[13], row.kp_v_per_m);
  EXPECT_EQ(row.*LogFields()[18], row.q5_rad);
}

TEST(RunLog, WriteThenReadIsExact) {
  const std::vector<LogRow> rows = AwkwardRows();
  const std::filesystem::path file = Temp("run_log_round_trip.csv");
  WriteLogCsv(file, rows);
  const std::vector<LogRow> back = ReadLogCsv(file);
  ASSERT_EQ(back.size(), rows.size());
  for (std::size_t k = 0; k < rows.size(); ++k) {
    const std::vector<double> a = Values(rows[k]), b = Values(back[k]);
    for (std::size_t i = 0; i < a.size(); ++i) {
      // bit for bit, the sign of -0 included
      EXPECT_EQ(std::memcmp(&a[i], &b[i], sizeof(double)), 0)
          << "row " << k << " column " << LogColumns()[i] << ": " << a[i] << " vs " << b[i];
    }
  }
  // no temporary file left beside it
  for (const auto& e : std::filesystem::directory_iterator(file.parent_path())) {
    EXPECT_EQ(e.path().filename().string().find("run_log_round_trip.csv.tmp"), std::string::npos)
        << e.path();
  }
}

TEST(RunLog, NanFieldsOfHardwareRunsReadBackAsNan) {
  // docs/io.md: on hardware mE_mujoco, y_true, q2, q5 are nan
  LogRow row;
  row.me_external_kg = std::numeric_limits<double>::quiet_NaN();
  row.y_true_m = row.me_external_kg;
  row.q2_m = 0.5;
  const std::filesystem::path file = Temp("run_log_nan.csv");
  WriteLogCsv(file, {row});
  const std::vector<LogRow> back = ReadLogCsv(file);
  ASSERT_EQ(back.size(), 1u);
  EXPECT_TRUE(std::isnan(back[0].me_external_kg));
  EXPECT_TRUE(std::isnan(back[0].y_true_m));
  EXPECT_EQ(back[0].q2_m, 0.5);
  EXPECT_TRUE(std::isnan(back[0].q5_rad));  // never set: a hardware row's default
}

// the InputError text of reading `text` as a log, or "" if it reads
std::string ReadError(const std::string& name, const std::string& text) {
  const std::filesystem::path file = Temp(name);
  std::ofstream(file) << text;
  try {
    ReadLogCsv(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(RunLog, MalformedFilesAreInputErrorsNamingFileAndLine) {
  const std::filesystem::path good = Temp("run_log_good.csv");
  WriteLogCsv(good, AwkwardRows());
  const std::string text = ReadText(good);
  const std::string header = text.substr(0, text.find('\n') + 1);
  const std::string first_row =
      text.substr(header.size(), text.find('\n', header.size()) + 1 - header.size());

  // another header
  std::string what = ReadError("log_bad_header.csv", "a,b,c\n" + first_row);
  EXPECT_NE(what.find("log_bad_header.csv: line 1"), std::string::npos) << what;
  // a word where a number belongs, on line 3
  std::string bad = first_row;
  bad.replace(0, bad.find(','), "oops");
  what = ReadError("log_word.csv", header + first_row + bad);
  EXPECT_NE(what.find("log_word.csv: line 3: column 't'"), std::string::npos) << what;
  // a row cut short: the first missing column is named
  const std::string cut = first_row.substr(0, first_row.rfind(','));
  what = ReadError("log_short.csv", header + cut + "\n");
  EXPECT_NE(what.find("log_short.csv: line 2: column 'q5'"), std::string::npos) << what;
  // a number with trailing junk
  std::string junk = first_row;
  junk.insert(junk.find(','), "x");
  what = ReadError("log_junk.csv", header + junk);
  EXPECT_NE(what.find("line 2"), std::string::npos) << what;
  // a row with cells beyond the header's 19
  std::string longer = first_row;
  longer.insert(longer.size() - 1, ",20,junk");
  what = ReadError("log_long.csv", header + longer);
  EXPECT_NE(what.find("log_long.csv: line 2: more than the 19 columns"), std::string::npos) << what;
  // a file that is not there
  EXPECT_THROW(ReadLogCsv(Temp("no_such_log.csv")), InputError);
}

TEST(RunLog, BlankLinesAreSkipped) {
  const std::filesystem::path good = Temp("run_log_blank_src.csv");
  WriteLogCsv(good, AwkwardRows());
  const std::string text = ReadText(good);
  const std::size_t cut = text.find('\n', text.find('\n') + 1) + 1;  // after row 1
  const std::filesystem::path file = Temp("run_log_blank.csv");
  std::ofstream(file) << text.substr(0, cut) << "\n" << text.substr(cut);
  EXPECT_EQ(ReadLogCsv(file).size(), AwkwardRows().size());
}

TEST(RunLog, WritingIntoAMissingFolderIsAnInputError) {
  EXPECT_THROW(WriteLogCsv("/nonexistent/folder/log.csv", AwkwardRows()), InputError);
}

}  // namespace
}  // namespace pneumarm::io
