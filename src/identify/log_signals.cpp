#include "pneumarm/identify/log_signals.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <optional>
#include <string>

#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::identify {
namespace {

std::string Format(const char* fmt, double a, double b = 0.0) {
  char buf[160];
  std::snprintf(buf, sizeof buf, fmt, a, b);
  return buf;
}

}  // namespace

LogSignals ReadLogSignals(const std::filesystem::path& file) {
  const std::vector<config::CsvRecord> records =
      config::ParseCsv(config::ReadInputFile(file, "log"), file.string());
  if (records.empty()) throw InputError(file.string() + ": the log is empty");
  const std::vector<std::string>& header = records.front().cells;
  const auto column = [&](const char* name) -> long {
    const auto it = std::find(header.begin(), header.end(), name);
    return it == header.end() ? -1 : static_cast<long>(it - header.begin());
  };
  const long ct = column("t"), cu = column("u"), cy = column("y");
  const long c1 = column("p1"), c2 = column("p2"), cm = column("mE_steiner");
  std::string missing;
  for (const auto& [name, index] : {std::pair<const char*, long>{"t", ct}, {"u", cu}, {"y", cy}}) {
    if (index < 0) missing += std::string(missing.empty() ? "" : ", ") + "'" + name + "'";
  }
  if (!missing.empty()) {
    throw InputError(file.string() + ": line " + std::to_string(records.front().line) +
                     ": the header has no column " + missing +
                     " (identification needs t [s], u [V] and y [m])");
  }
  const bool pressures = c1 >= 0 && c2 >= 0;
  LogSignals s;
  s.file = file;
  for (std::size_t r = 1; r < records.size(); ++r) {
    const config::CsvRecord& record = records[r];
    const std::string where = file.string() + ": line " + std::to_string(record.line) + ": ";
    if (record.cells.size() != header.size()) {
      throw InputError(where + std::to_string(record.cells.size()) + " cells, the header has " +
                       std::to_string(header.size()));
    }
    const auto number = [&](long index) {
      const std::string& cell = record.cells[static_cast<std::size_t>(index)];
      const std::optional<double> v = config::ParseNumber(cell);
      if (!v || !std::isfinite(*v)) {
        throw InputError(where + "column '" + header[static_cast<std::size_t>(index)] +
                         "' is not a finite number ('" + cell + "')");
      }
      return *v;
    };
    s.t_s.push_back(number(ct));
    s.u_v.push_back(number(cu));
    s.y_m.push_back(number(cy));
    if (pressures) {
      s.p1_pa.push_back(number(c1));
      s.p2_pa.push_back(number(c2));
    }
    if (cm >= 0) s.mass_kg.push_back(number(cm));
  }
  return s;
}

void CheckLogSignals(LogSignals& s, const SignalRequirements& req) {
  const std::string where = s.file.string() + ": ";
  const std::size_t n = s.t_s.size();
  if (n < 2 || n < req.min_samples) {
    throw InputError(where + "too short: " + std::to_string(n) + " rows, identification needs " +
                     std::to_string(req.min_samples));
  }
  std::vector<double> dt(n - 1);
  for (std::size_t i = 0; i + 1 < n; ++i) {
    dt[i] = s.t_s[i + 1] - s.t_s[i];
    if (!(dt[i] > 0.0)) {
      throw InputError(where + "line " + std::to_string(i + 3) +
                       ": time does not increase (t = " + Format("%.9g s after %.9g s)", s.t_s[i + 1], s.t_s[i]));
    }
  }
  std::vector<double> sorted = dt;
  std::nth_element(sorted.begin(), sorted.begin() + sorted.size() / 2, sorted.end());
  const double period = sorted[sorted.size() / 2];
  for (std::size_t i = 0; i < dt.size(); ++i) {
    if (std::abs(dt[i] - period) > req.time_tolerance * period) {
      throw InputError(where + "line " + std::to_string(i + 3) + ": non-uniform time: a step of " +
                       Format("%.6g s where the log's period is %.6g s", dt[i], period) +
                       " (identification needs uniform sampling)");
    }
  }
  const double duration = s.t_s.back() - s.t_s.front();
  if (duration < req.min_duration_s) {
    throw InputError(where + "too short: " + MessageNumberBeside(duration, req.min_duration_s) +
                     " s from the first row to the last, identification needs " +
                     MessageNumber(req.min_duration_s) + " s");
  }
  std::size_t saturated = 0;
  double mean = 0.0;
  for (double u : s.u_v) {
    saturated += std::abs(u) >= 0.999 * req.saturation_v;
    mean += u / static_cast<double>(n);
  }
  const double fraction = static_cast<double>(saturated) / static_cast<double>(n);
  if (fraction > req.max_saturated_fraction) {
    throw InputError(where + "the valve command is saturated (|u| >= " +
                     Format("%.3g V) in %.0f %% of the rows", req.saturation_v, 100.0 * fraction) +
                     ": the log says nothing about the linear range");
  }
  double var = 0.0;
  for (double u : s.u_v) var += (u - mean) * (u - mean) / static_cast<double>(n);
  if (std::sqrt(var) < req.min_command_std_v) {
    throw InputError(where + "no excitation: the valve command varies by " +
                     Format("%.3g V (standard deviation), identification needs %.3g V",
                            std::sqrt(var), req.min_command_std_v));
  }
  const auto [lo, hi] = std::minmax_element(s.y_m.begin(), s.y_m.end());
  if (*hi - *lo < req.min_position_range_m) {
    throw InputError(where + "no excitation: the piston moved " +
                     Format("%.3g mm in all, identification needs %.3g mm", (*hi - *lo) * 1e3,
                            req.min_position_range_m * 1e3));
  }
  s.period_s = period;
}

}  // namespace pneumarm::identify
