#include "pneumarm/sweep/results_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

std::string FormatMetric(double value) {
  if (!std::isfinite(value)) return "";
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

std::vector<double> MetricValues(const experiment::RunMetrics& m) {
  return {m.steady_state_max_mm, m.steady_state_avg_mm, m.tracking_max_mm,
          m.tracking_avg_mm,     m.tracking_rms_mm,     m.chattering_v_per_s,
          m.u_power_share_above_10hz, m.u_max_abs_v};
}

std::string Quote(const std::string& text) {
  std::string q = "\"";
  for (const char c : text) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

std::string JoinCsv(const std::vector<std::string>& cells) {
  std::string line;
  for (std::size_t i = 0; i < cells.size(); ++i) line += (i ? "," : "") + cells[i];
  return line;
}

}  // namespace

const std::vector<std::string>& MetricColumns() {
  static const std::vector<std::string> columns = {
      "steady_state_max_mm", "steady_state_avg_mm", "tracking_max_mm",
      "tracking_avg_mm",     "tracking_rms_mm",     "chattering_v_per_s",
      "u_power_share_above_10hz", "u_max_abs_v"};
  return columns;
}

ResultRow RowOf(const ResultsTable& table, std::size_t row) {
  const std::vector<config::CsvRecord> records =
      config::ParseCsv(table.lines.at(row), "results.csv row");
  ResultRow r;
  if (!records.empty()) r.cells = records.front().cells;
  r.ran = r.cells.size() == table.header.size() && r.cells.back().empty();
  r.cells.resize(table.header.size() - 1);
  return r;
}

ResultsTable MakeTable(const SweepSpec& sweep, const Shard& shard,
                       const std::vector<CaseResult>& results) {
  ResultsTable t;
  t.sweep = sweep.name;
  t.hash = sweep.hash;
  t.design = DesignName(sweep.design);
  t.total_cases = sweep.cases.size();
  t.shard = shard;
  t.header.push_back("index");
  for (const Parameter& p : sweep.parameters) t.header.push_back(p.path);
  for (const std::string& m : MetricColumns()) t.header.push_back(m);
  t.header.push_back("error");
  for (const CaseResult& r : results) {
    std::vector<std::string> cells{std::to_string(r.index)};
    for (const std::string& v : sweep.cases.at(r.index)) cells.push_back(v);
    const std::vector<double> metrics = MetricValues(r.metrics);
    for (const double m : metrics) cells.push_back(r.ok ? FormatMetric(m) : "");
    cells.push_back(r.ok ? "" : Quote(r.error));
    t.indices.push_back(r.index);
    t.lines.push_back(JoinCsv(cells));
  }
  return t;
}

nlohmann::ordered_json Summary(const ResultsTable& t) {
  nlohmann::ordered_json j;
  j["sweep"] = t.sweep;
  j["spec_hash"] = t.hash;
  j["design"] = t.design;
  j["cases_total"] = t.total_cases;
  j["shard"] = {{"index", t.shard.index}, {"count", t.shard.count}};
  if (t.claimed) j["shard"]["cases"] = "claimed";
  const std::size_t metric_begin = t.header.size() - 1 - MetricColumns().size();
  std::vector<std::vector<double>> values(MetricColumns().size());
  std::vector<std::size_t> failed;
  for (std::size_t r = 0; r < t.lines.size(); ++r) {
    const ResultRow row = RowOf(t, r);
    if (!row.ran) failed.push_back(t.indices[r]);
    for (std::size_t m = 0; m < values.size(); ++m) {
      const std::string& cell = row.cells.at(metric_begin + m);
      if (!cell.empty()) values[m].push_back(std::strtod(cell.c_str(), nullptr));
    }
  }
  j["cases"] = t.lines.size();
  j["completed"] = t.lines.size() - failed.size();
  j["failed"] = failed.size();
  j["failed_indices"] = failed;
  nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
  for (std::size_t m = 0; m < values.size(); ++m) {
    nlohmann::ordered_json s;
    s["cases"] = values[m].size();
    if (values[m].empty()) {
      s["min"] = s["mean"] = s["max"] = nullptr;
    } else {
      double lo = values[m][0], hi = values[m][0], sum = 0.0;
      for (const double v : values[m]) {
        lo = std::min(lo, v);
        hi = std::max(hi, v);
        sum += v;
      }
      s["min"] = lo;
      s["mean"] = sum / static_cast<double>(values[m].size());
      s["max"] = hi;
    }
    metrics[MetricColumns()[m]] = s;
  }
  j["metrics"] = metrics;
  return j;
}

void WriteTable(const std::filesystem::path& dir, const ResultsTable& t) {
  std::string csv = JoinCsv(t.header) + "\n";
  for (const std::string& line : t.lines) csv += line + "\n";
  config::WriteFileAtomically(dir / "results.csv", csv);
  config::WriteFileAtomically(dir / "summary.json", Summary(t).dump(2) + "\n");
}

ResultsTable ReadTable(const std::filesystem::path& dir) {
  const std::filesystem::path summary_file = dir / "summary.json";
  const std::filesystem::path csv_file = dir / "results.csv";
  ResultsTable t;
  try {
    const nlohmann::json j = nlohmann::json::parse(config::ReadInputFile(summary_file, "sweep summary"));
    t.sweep = j.at("sweep").get<std::string>();
    t.hash = j.at("spec_hash").get<std::string>();
    t.design = j.at("design").get<std::string>();
    t.total_cases = j.at("cases_total").get<std::size_t>();
    t.shard.index = j.at("shard").at("index").get<std::size_t>();
    t.shard.count = j.at("shard").at("count").get<std::size_t>();
    t.claimed = j.at("shard").value("cases", "") == "claimed";
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary_file.string() + ": not a sweep summary: " + e.what());
  }
  const std::vector<config::CsvRecord> records =
      config::ParseCsv(config::ReadInputFile(csv_file, "sweep's results"), csv_file.string());
  if (records.empty()) throw InputError(csv_file.string() + ": empty, expected a header");
  t.header = records.front().cells;
  if (records.front().line != 1 || t.header.size() < 2 + MetricColumns().size() ||
      t.header.front() != "index" || t.header.back() != "error") {
    throw InputError(csv_file.string() + ": line 1: not the header of a sweep's results");
  }
  for (std::size_t i = 1; i < records.size(); ++i) {
    const config::CsvRecord& record = records[i];
    const std::string& index = record.cells.front();
    const auto [end, ec] = std::from_chars(index.data(), index.data() + index.size(), t.indices.emplace_back());
    if (record.cells.size() != t.header.size() || ec != std::errc() ||
        end != index.data() + index.size()) {
      throw InputError(csv_file.string() + ": line " + std::to_string(record.line) +
                       ": expected " + std::to_string(t.header.size()) +
                       " cells starting with the case index");
    }
    t.lines.push_back(record.text);
  }
  return t;
}

}  // namespace pneumarm::sweep
