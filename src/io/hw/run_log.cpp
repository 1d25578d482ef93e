#include "pneumarm/io/hw/run_log.hpp"

#include <array>
#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/input_file.hpp"

namespace pneumarm::io {
namespace {

constexpr std::size_t kColumns = 19;

// the row's fields in column order
std::array<double*, kColumns> Fields(LogRow& r) {
  std::array<double*, kColumns> fields{};
  for (std::size_t i = 0; i < kColumns; ++i) fields[i] = &(r.*LogFields()[i]);
  return fields;
}

}  // namespace

const std::vector<double LogRow::*>& LogFields() {
  static const std::vector<double LogRow::*> fields = {
      &LogRow::t_s,           &LogRow::y_d_m,         &LogRow::y_m,
      &LogRow::e_m,           &LogRow::u_v,           &LogRow::p1_pa,
      &LogRow::p2_pa,         &LogRow::me_steiner_kg, &LogRow::me_external_kg,
      &LogRow::q3_m,          &LogRow::q3_d_m,        &LogRow::q4_rad,
      &LogRow::q4_d_rad,      &LogRow::kp_v_per_m,    &LogRow::kv_v_s_per_m,
      &LogRow::ka_v_s2_per_m, &LogRow::y_true_m,      &LogRow::q2_m,
      &LogRow::q5_rad};
  return fields;
}

LogRow MakeLogRow(const control::Telemetry& telemetry, const PlantTruth& truth) noexcept {
  LogRow row;
  static_cast<control::Telemetry&>(row) = telemetry;
  static_cast<PlantTruth&>(row) = truth;
  return row;
}

double MaxLogDuration_s(double period_s) {
  return std::floor(kMaxLogBytes / sizeof(LogRow) - 1.0) * period_s;
}

std::string LogDurationProblem(double duration_s, double period_s) {
  char msg[320];
  if (!std::isfinite(duration_s)) {
    std::snprintf(msg, sizeof msg, "%g s: expected a finite number of seconds", duration_s);
    return msg;
  }
  if (!(duration_s >= period_s)) {
    std::snprintf(msg, sizeof msg, "%.6g s is shorter than one control period (%.6g s)",
                  duration_s, period_s);
    return msg;
  }
  const double max_s = MaxLogDuration_s(period_s);
  if (!(duration_s <= max_s)) {
    std::snprintf(msg, sizeof msg,
                  "%.6g s is longer than %.6g s (%.1f min), the most whose log (%zu bytes per "
                  "%.6g s period) fits in the %.0f MiB a run may keep in memory",
                  duration_s, max_s, max_s / 60.0, sizeof(LogRow), period_s,
                  kMaxLogBytes / (1024.0 * 1024.0));
    return msg;
  }
  return "";
}

const std::vector<std::string>& LogColumns() {
  static const std::vector<std::string> columns = {
      "t",    "y_d", "y",    "e",  "u",  "p1", "p2",     "mE_steiner", "mE_mujoco", "q3",
      "q3_d", "q4",  "q4_d", "kp", "kv", "ka", "y_true", "q2",         "q5"};
  return columns;
}

std::string FormatLogRow(const LogRow& row) {
  LogRow copy = row;
  // the shortest text that reads back to the same double (std::to_chars), a fifth of
  // the time of printf's %.17g, which was more than a 60 s run at 1.8 ms took
  char line[kColumns * 32];
  char* end = line;
  for (double* f : Fields(copy)) {
    if (end != line) *end++ = ',';
    end = std::to_chars(end, line + sizeof line, *f).ptr;
  }
  return std::string(line, end);
}

void WriteLogCsv(const std::filesystem::path& file, const std::vector<LogRow>& rows) {
  config::AtomicFile out(file);
  std::string header;
  for (const auto& c : LogColumns()) header += (header.empty() ? "" : ",") + c;
  out.stream() << header << '\n';
  for (const LogRow& row : rows) out.stream() << FormatLogRow(row) << '\n';
  out.Commit();
}

std::vector<LogRow> ReadLogCsv(const std::filesystem::path& file) {
  const std::vector<config::CsvRecord> records =
      config::ParseCsv(config::ReadInputFile(file, "log"), file.string());
  std::string header;
  for (const auto& c : LogColumns()) header += (header.empty() ? "" : ",") + c;
  if (records.empty() || records.front().line != 1 || records.front().text != header) {
    throw InputError(file.string() + ": line 1: not a pneumarm log (expected the header '" +
                     header + "')");
  }
  std::vector<LogRow> rows;
  rows.reserve(records.size() - 1);
  for (std::size_t r = 1; r < records.size(); ++r) {
    const config::CsvRecord& record = records[r];
    const std::string where = file.string() + ": line " + std::to_string(record.line) + ": ";
    if (record.cells.size() > kColumns) {
      throw InputError(where + "more than the " + std::to_string(kColumns) +
                       " columns of the header");
    }
    LogRow row;
    std::size_t i = 0;
    for (double* f : Fields(row)) {
      const std::optional<double> v =
          i < record.cells.size() ? config::ParseNumber(record.cells[i]) : std::nullopt;
      if (!v) throw InputError(where + "column '" + LogColumns()[i] + "' is not a number");
      *f = *v;
      ++i;
    }
    rows.push_back(row);
  }
  return rows;
}

}  // namespace pneumarm::io
