#include "pneumarm/sweep/results_table.hpp"

#include <charconv>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <algorithm>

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

constexpr double kUndefined = std::numeric_limits<double>::quiet_NaN();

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

// a metric as results.csv holds it: the value of its %.9g text (NaN stays undefined)
double AsWritten(double value) {
  return std::isfinite(value) ? std::strtod(FormatMetric(value).c_str(), nullptr) : value;
}

std::string Where(const std::filesystem::path& csv_file, std::size_t line, const std::string& index) {
  return csv_file.string() + ": line " + std::to_string(line) + " (case " + index + ")";
}

}  // namespace

std::string RowText(const ResultRow& row) {
  std::vector<std::string> cells{std::to_string(row.index)};
  for (const std::string& v : row.values) cells.push_back(v);
  for (const double m : row.metrics) cells.push_back(row.ran() ? FormatMetric(m) : "");
  cells.push_back(row.ran() ? "" : Quote(row.error));
  return JoinCsv(cells);
}

std::string RowHash(const ResultRow& row) {
  return TextHash(row.spec_hash + '\0' + CaseFailureName(row.failure) + '\0' + RowText(row));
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
    ResultRow row;
    row.index = r.index;
    row.values = sweep.cases.at(r.index);
    row.failure = r.ok ? CaseFailure::kNone : r.failure;
    if (!r.ok && row.failure == CaseFailure::kNone) row.failure = CaseFailure::kInternal;
    row.error = r.ok ? "" : r.error;
    row.spec_hash = r.spec_hash;
    for (const double m : MetricValues(r.metrics)) {
      row.metrics.push_back(r.ok ? AsWritten(m) : kUndefined);
    }
    t.rows.push_back(std::move(row));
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
  std::vector<std::vector<double>> values(MetricColumns().size());
  std::vector<std::size_t> failed;
  for (const ResultRow& row : t.rows) {
    if (!row.ran()) failed.push_back(row.index);
    for (std::size_t m = 0; m < values.size() && row.ran(); ++m) {
      // only finite metrics: an undefined one (NaN) is left out, an infinite one made
      // its case fail
      if (std::isfinite(row.metrics.at(m))) values[m].push_back(row.metrics[m]);
    }
  }
  j["cases"] = t.rows.size();
  j["completed"] = t.rows.size() - failed.size();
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
  nlohmann::ordered_json rows = nlohmann::ordered_json::array();
  for (const ResultRow& row : t.rows) {
    rows.push_back({{"index", row.index},
                    {"spec_hash", row.spec_hash},
                    {"failure", CaseFailureName(row.failure)},
                    {"row_hash", RowHash(row)}});
  }
  j["rows"] = rows;
  return j;
}

void WriteTable(const std::filesystem::path& dir, const ResultsTable& t) {
  std::string csv = JoinCsv(t.header) + "\n";
  for (const ResultRow& row : t.rows) csv += RowText(row) + "\n";
  config::WriteFileAtomically(dir / "results.csv", csv);
  config::WriteFileAtomically(dir / "summary.json", Summary(t).dump(2) + "\n");
}

ResultsTable ReadTable(const std::filesystem::path& dir) {
  const std::filesystem::path summary_file = dir / "summary.json";
  const std::filesystem::path csv_file = dir / "results.csv";
  ResultsTable t;
  // per row of summary.json: index, spec hash, failure, row hash
  struct Stamp {
    std::size_t index;
    std::string spec_hash, failure, row_hash;
  };
  std::vector<Stamp> stamps;
  try {
    const nlohmann::json j = nlohmann::json::parse(config::ReadInputFile(summary_file, "sweep summary"));
    t.sweep = j.at("sweep").get<std::string>();
    t.hash = j.at("spec_hash").get<std::string>();
    t.design = j.at("design").get<std::string>();
    t.total_cases = j.at("cases_total").get<std::size_t>();
    t.shard.index = j.at("shard").at("index").get<std::size_t>();
    t.shard.count = j.at("shard").at("count").get<std::size_t>();
    t.claimed = j.at("shard").value("cases", "") == "claimed";
    for (const nlohmann::json& r : j.at("rows")) {
      stamps.push_back({r.at("index").get<std::size_t>(), r.at("spec_hash").get<std::string>(),
                        r.at("failure").get<std::string>(), r.at("row_hash").get<std::string>()});
    }
  } catch (const nlohmann::json::exception& e) {
    throw InputError(summary_file.string() + ": not a sweep summary: " + e.what());
  }
  const std::vector<config::CsvRecord> records =
      config::ParseCsv(config::ReadInputFile(csv_file, "sweep's results"), csv_file.string());
  if (records.empty()) throw InputError(csv_file.string() + ": empty, expected a header");
  t.header = records.front().cells;
  const std::size_t metrics = MetricColumns().size();
  if (records.front().line != 1 || t.header.size() < 2 + metrics ||
      t.header.front() != "index" || t.header.back() != "error" ||
      !std::equal(MetricColumns().begin(), MetricColumns().end(),
                  t.header.end() - 1 - static_cast<std::ptrdiff_t>(metrics))) {
    throw InputError(csv_file.string() + ": line 1: not the header of a sweep's results");
  }
  const std::size_t parameters = t.header.size() - 2 - metrics;
  std::vector<bool> numeric(parameters);
  for (std::size_t p = 0; p < parameters; ++p) numeric[p] = NumericPath(t.header[1 + p]);
  if (records.size() - 1 != stamps.size()) {
    throw InputError(csv_file.string() + ": " + std::to_string(records.size() - 1) +
                     " rows, but " + summary_file.string() + " lists " +
                     std::to_string(stamps.size()));
  }
  for (std::size_t i = 1; i < records.size(); ++i) {
    const config::CsvRecord& record = records[i];
    const std::string& index = record.cells.front();
    ResultRow row;
    const auto [end, ec] = std::from_chars(index.data(), index.data() + index.size(), row.index);
    if (record.cells.size() != t.header.size() || ec != std::errc() ||
        end != index.data() + index.size()) {
      throw InputError(csv_file.string() + ": line " + std::to_string(record.line) +
                       ": expected " + std::to_string(t.header.size()) +
                       " cells starting with the case index");
    }
    const std::string where = Where(csv_file, record.line, index);
    for (std::size_t p = 0; p < parameters; ++p) {
      const std::string& cell = record.cells[1 + p];
      const std::optional<double> v = config::ParseNumber(cell);
      if (numeric[p] && !(v && std::isfinite(*v))) {
        throw InputError(where + ": column " + t.header[1 + p] + ": '" + cell +
                         "' is not a finite number, and the key is numeric");
      }
      row.values.push_back(cell);
    }
    row.error = record.cells.back();
    const Stamp& stamp = stamps[i - 1];
    if (!CaseFailureNamed(stamp.failure, &row.failure) ||
        (row.failure == CaseFailure::kNone) != row.error.empty()) {
      throw InputError(where + ": its error cell does not agree with the failure '" +
                       stamp.failure + "' " + summary_file.string() + " gives it");
    }
    for (std::size_t m = 0; m < metrics; ++m) {
      const std::string& cell = record.cells[1 + parameters + m];
      const std::optional<double> v = config::ParseNumber(cell);
      if (!cell.empty() && !(v && std::isfinite(*v))) {
        throw InputError(where + ": column " + MetricColumns()[m] + ": '" + cell +
                         "' is not a finite number (an undefined metric is an empty cell)");
      }
      if (!cell.empty() && !row.ran()) {
        throw InputError(where + ": column " + MetricColumns()[m] +
                         ": a failed case has no metrics, got '" + cell + "'");
      }
      row.metrics.push_back(cell.empty() ? kUndefined : *v);
    }
    row.spec_hash = stamp.spec_hash;
    if (stamp.index != row.index || stamp.row_hash != RowHash(row)) {
      throw InputError(where + ": the row is not the one the run wrote for case " +
                       std::to_string(stamp.index) + " (its hash is not " +
                       summary_file.string() + "'s row_hash " + stamp.row_hash +
                       "): edited, or another case's");
    }
    t.rows.push_back(std::move(row));
  }
  return t;
}

}  // namespace pneumarm::sweep
