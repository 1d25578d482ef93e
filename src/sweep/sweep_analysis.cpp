#include "pneumarm/sweep/sweep_analysis.hpp"

#include <gsl/gsl_sort.h>
#include <gsl/gsl_statistics_double.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <limits>
#include <optional>
#include <utility>

#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/plot/gnuplot.hpp"

namespace pneumarm::sweep {
namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

// a parameter's cell as a number; NaN when it is not one (a name: controller.type)
double Number(const std::string& cell) {
  const std::optional<double> v = config::ParseNumber(cell);
  return v && std::isfinite(*v) ? *v : kNaN;
}

// columns of a results table
struct Columns {
  std::size_t first_parameter = 1;
  std::size_t first_metric = 0;  // one past the last parameter
  std::size_t metrics = 0;
};

Columns ColumnsOf(const ResultsTable& t) {
  Columns c;
  c.metrics = MetricColumns().size();
  c.first_metric = t.header.size() - 1 - c.metrics;
  return c;
}

// every row's cells before its metrics (index, values) and whether it ran
struct Rows {
  std::vector<std::vector<std::string>> cells;
  std::vector<bool> ran;
};

Rows ReadRows(const ResultsTable& t) {
  Rows r;
  for (const ResultRow& row : t.rows) {
    std::vector<std::string> cells{std::to_string(row.index)};
    cells.insert(cells.end(), row.values.begin(), row.values.end());
    r.cells.push_back(std::move(cells));
    r.ran.push_back(row.ran());
  }
  return r;
}

double Quantile(const std::vector<double>& sorted, double f) {
  return gsl_stats_quantile_from_sorted_data(sorted.data(), 1, sorted.size(), f);
}

std::string Cell(double v, const char* format = "%.3g") {
  if (!std::isfinite(v)) return "-";
  char text[48];
  std::snprintf(text, sizeof text, format, v);
  return text;
}

nlohmann::ordered_json JsonNumber(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

}  // namespace

SweepStatistics AnalyseSweep(const ResultsTable& table, const std::string& source) {
  if (table.rows.empty()) throw InputError(source + ": results.csv has no case to analyse");
  const Columns c = ColumnsOf(table);
  const Rows rows = ReadRows(table);
  SweepStatistics s;
  s.sweep = table.sweep;
  s.cases = table.rows.size();
  for (bool ran : rows.ran) s.failed += ran ? 0 : 1;

  // the metrics over the cases that ran
  std::vector<std::vector<double>> metric_values(c.metrics);
  for (std::size_t m = 0; m < c.metrics; ++m) {
    MetricDistribution d;
    d.metric = MetricColumns()[m];
    for (std::size_t i = 0; i < rows.cells.size(); ++i) {
      const double v = table.rows[i].metrics.at(m);
      d.values.push_back(rows.ran[i] && std::isfinite(v) ? v : kNaN);
    }
    std::vector<double> finite;
    for (double v : d.values) {
      if (std::isfinite(v)) finite.push_back(v);
    }
    d.count = finite.size();
    if (finite.empty()) {
      d.mean = d.min = d.p05 = d.median = d.p95 = d.max = kNaN;
    } else {
      std::sort(finite.begin(), finite.end());
      d.mean = gsl_stats_mean(finite.data(), 1, finite.size());
      d.min = finite.front();
      d.max = finite.back();
      d.p05 = Quantile(finite, 0.05);
      d.median = Quantile(finite, 0.5);
      d.p95 = Quantile(finite, 0.95);
    }
    s.metrics.push_back(d);
  }

  // the varied numeric parameters and their rank correlations with each metric
  for (std::size_t p = c.first_parameter; p < c.first_metric; ++p) {
    // a numeric key's column must hold numbers; another (a name) is not correlated
    const bool numeric_key = NumericPath(table.header[p]);
    std::vector<double> values;
    bool numeric = true;
    for (const auto& cells : rows.cells) {
      values.push_back(Number(cells[p]));
      numeric = numeric && std::isfinite(values.back());
      if (numeric_key && !numeric) {
        throw InputError(source + ": case " + cells[0] + ": column " + table.header[p] + ": '" +
                         cells[p] + "' is not a finite number, and the key is numeric");
      }
    }
    if (!numeric) continue;
    if (std::all_of(values.begin(), values.end(), [&](double v) { return v == values.front(); })) {
      continue;
    }
    s.varied.push_back(table.header[p]);
    for (const MetricDistribution& d : s.metrics) {
      std::vector<double> x, y;
      for (std::size_t i = 0; i < values.size(); ++i) {
        if (!std::isfinite(d.values[i])) continue;
        x.push_back(values[i]);
        y.push_back(d.values[i]);
      }
      Sensitivity sens;
      sens.parameter = table.header[p];
      sens.metric = d.metric;
      sens.count = x.size();
      sens.spearman = kNaN;
      const bool constant =
          y.empty() || std::all_of(y.begin(), y.end(), [&](double v) { return v == y.front(); });
      if (x.size() >= 3 && !constant) {
        std::vector<double> work(2 * x.size());
        sens.spearman = gsl_stats_spearman(x.data(), 1, y.data(), 1, x.size(), work.data());
      }
      s.sensitivities.push_back(sens);
    }
  }
  // in the metrics' order, within one metric the largest |rho| first (a stable sort:
  // ties keep the file's order; an undefined rho last)
  const auto rank = [](const Sensitivity& x) {
    const auto& cols = MetricColumns();
    return std::find(cols.begin(), cols.end(), x.metric) - cols.begin();
  };
  const auto size = [](const Sensitivity& x) {
    return std::isfinite(x.spearman) ? std::abs(x.spearman) : -1.0;
  };
  std::stable_sort(s.sensitivities.begin(), s.sensitivities.end(),
                   [&](const Sensitivity& a, const Sensitivity& b) {
                     if (rank(a) != rank(b)) return rank(a) < rank(b);
                     return size(a) > size(b);
                   });
  return s;
}

std::vector<PairedComparison> ComparePaired(const ResultsTable& first,
                                            const std::string& first_source,
                                            const ResultsTable& second,
                                            const std::string& second_source) {
  const std::string both = first_source + " and " + second_source;
  if (first.header != second.header) {
    throw InputError(both +
                     ": the results have different columns; a paired comparison needs "
                     "two sweeps over the same parameters");
  }
  if (first.rows.size() != second.rows.size()) {
    throw InputError(both + ": " + std::to_string(first.rows.size()) + " against " +
                     std::to_string(second.rows.size()) +
                     " cases; a paired comparison needs the same cases");
  }
  const Columns c = ColumnsOf(first);
  const Rows a = ReadRows(first), b = ReadRows(second);
  // a column fixed within each sweep may differ between them (the treatment, e.g.
  // controller.type); every other value must be the same case by case
  const auto fixed = [](const Rows& r, std::size_t p) {
    for (const auto& cells : r.cells) {
      if (cells[p] != r.cells.front()[p]) return false;
    }
    return true;
  };
  for (std::size_t i = 0; i < a.cells.size(); ++i) {
    for (std::size_t p = 0; p < c.first_metric; ++p) {
      if (a.cells[i][p] != b.cells[i][p] && !(p > 0 && fixed(a, p) && fixed(b, p))) {
        throw InputError(both + ": case " + a.cells[i][0] + " differs in " + first.header[p] +
                         " ('" + a.cells[i][p] + "' against '" + b.cells[i][p] +
                         "'): not the same sampled cases");
      }
    }
  }
  std::vector<PairedComparison> out;
  for (std::size_t m = 0; m < c.metrics; ++m) {
    PairedComparison pc;
    pc.metric = MetricColumns()[m];
    std::vector<double> ratios;
    for (std::size_t i = 0; i < a.cells.size(); ++i) {
      if (!a.ran[i] || !b.ran[i]) continue;
      const double x = first.rows[i].metrics.at(m);
      const double y = second.rows[i].metrics.at(m);
      if (!std::isfinite(x) || !std::isfinite(y)) continue;
      ++pc.pairs;
      pc.first_below += x < y ? 1 : 0;
      if (x > 0.0 && y > 0.0) ratios.push_back(x / y);
    }
    if (pc.pairs > 0) {
      // Wilson score interval at 95 % (z = 1.96)
      const double n = static_cast<double>(pc.pairs), z = 1.959963984540054;
      const double f = pc.first_below / n;
      const double centre = (f + z * z / (2 * n)) / (1 + z * z / n);
      const double half = z / (1 + z * z / n) * std::sqrt(f * (1 - f) / n + z * z / (4 * n * n));
      pc.fraction = f;
      pc.low95 = std::max(0.0, centre - half);
      pc.high95 = std::min(1.0, centre + half);
    } else {
      pc.fraction = pc.low95 = pc.high95 = kNaN;
    }
    if (ratios.empty()) {
      pc.median_ratio = kNaN;
    } else {
      std::sort(ratios.begin(), ratios.end());
      pc.median_ratio = Quantile(ratios, 0.5);
    }
    out.push_back(pc);
  }
  return out;
}

nlohmann::ordered_json AnalysisJson(const std::vector<SweepStatistics>& sweeps,
                                    const std::vector<PairedComparison>& paired) {
  nlohmann::ordered_json j;
  j["sweeps"] = nlohmann::ordered_json::array();
  for (const SweepStatistics& s : sweeps) {
    nlohmann::ordered_json o;
    o["sweep"] = s.sweep;
    o["cases"] = s.cases;
    o["failed"] = s.failed;
    o["varied"] = s.varied;
    nlohmann::ordered_json metrics = nlohmann::ordered_json::object();
    for (const MetricDistribution& d : s.metrics) {
      metrics[d.metric] = {
          {"count", d.count},         {"mean", JsonNumber(d.mean)},     {"min", JsonNumber(d.min)},
          {"p05", JsonNumber(d.p05)}, {"median", JsonNumber(d.median)}, {"p95", JsonNumber(d.p95)},
          {"max", JsonNumber(d.max)}};
    }
    o["metrics"] = metrics;
    nlohmann::ordered_json sens = nlohmann::ordered_json::array();
    for (const Sensitivity& x : s.sensitivities) {
      sens.push_back({{"metric", x.metric},
                      {"parameter", x.parameter},
                      {"spearman", JsonNumber(x.spearman)},
                      {"count", x.count}});
    }
    o["sensitivity"] = sens;
    j["sweeps"].push_back(o);
  }
  if (!paired.empty()) {
    nlohmann::ordered_json p = nlohmann::ordered_json::array();
    for (const PairedComparison& c : paired) {
      p.push_back({{"metric", c.metric},
                   {"pairs", c.pairs},
                   {"first_below", c.first_below},
                   {"fraction", JsonNumber(c.fraction)},
                   {"low95", JsonNumber(c.low95)},
                   {"high95", JsonNumber(c.high95)},
                   {"median_ratio", JsonNumber(c.median_ratio)}});
    }
    j["paired"] = {{"first", sweeps.at(0).sweep}, {"second", sweeps.at(1).sweep}, {"metrics", p}};
  }
  return j;
}

std::string AnalysisText(const std::vector<SweepStatistics>& sweeps,
                         const std::vector<PairedComparison>& paired) {
  std::string t;
  for (const SweepStatistics& s : sweeps) {
    t += "## " + s.sweep + ": " + std::to_string(s.cases) + " cases, " + std::to_string(s.failed) +
         " failed\n\n";
    t += "| metric | mean | p05 | median | p95 | max |\n|---|---|---|---|---|---|\n";
    for (const MetricDistribution& d : s.metrics) {
      t += "| " + d.metric + " | " + Cell(d.mean) + " | " + Cell(d.p05) + " | " + Cell(d.median) +
           " | " + Cell(d.p95) + " | " + Cell(d.max) + " |\n";
    }
    t += "\nSpearman rank correlation, per metric the varied parameters by |rho|:\n\n";
    t += "| metric |";
    for (std::size_t i = 0; i < s.varied.size(); ++i) t += " " + std::to_string(i + 1) + " |";
    t += "\n|---|";
    for (std::size_t i = 0; i < s.varied.size(); ++i) t += "---|";
    t += "\n";
    std::string metric;
    for (const Sensitivity& x : s.sensitivities) {
      if (x.metric != metric) {
        t += (metric.empty() ? "| " : "\n| ") + x.metric + " |";
        metric = x.metric;
      }
      t += " " + x.parameter + " " + Cell(x.spearman, "%+.2f") + " |";
    }
    t += "\n\n";
  }
  if (!paired.empty()) {
    t += "## " + sweeps.at(0).sweep + " against " + sweeps.at(1).sweep + ", case by case\n\n";
    t += "| metric | pairs | first below second | 95 % interval | median ratio first/second |\n";
    t += "|---|---|---|---|---|\n";
    for (const PairedComparison& c : paired) {
      t += "| " + c.metric + " | " + std::to_string(c.pairs) + " | " +
           Cell(100.0 * c.fraction, "%.1f %%") + " | " + Cell(100.0 * c.low95, "%.1f") + "-" +
           Cell(100.0 * c.high95, "%.1f %%") + " | " + Cell(c.median_ratio, "%.2f") + " |\n";
    }
  }
  return t;
}

std::vector<std::filesystem::path> WriteHistograms(const std::filesystem::path& dir,
                                                   const std::vector<SweepStatistics>& sweeps) {
  if (sweeps.empty()) return {};
  const char* const colours[] = {"#1f77b4", "#d62728", "#2ca02c", "#9467bd"};
  constexpr int kBins = 30;
  std::vector<plot::GnuplotData> data;
  std::vector<std::string> outputs;
  std::string script;
  for (std::size_t m = 0; m < sweeps.front().metrics.size(); ++m) {
    const std::string metric = sweeps.front().metrics[m].metric;
    // one bin width for all sweeps: the range of every value
    double lo = std::numeric_limits<double>::infinity(), hi = -lo;
    for (const SweepStatistics& s : sweeps) {
      if (s.metrics[m].count == 0) continue;
      lo = std::min(lo, s.metrics[m].min);
      hi = std::max(hi, s.metrics[m].max);
    }
    if (!(lo <= hi)) continue;
    const double width = hi > lo ? (hi - lo) / kBins : std::max(1e-12, std::abs(lo) * 1e-3);
    const std::string file = "histogram_" + metric + ".png";
    outputs.push_back(file);
    script += plot::GnuplotPngTerminal(900, 600);
    script += "set output '" + file + "'\nset title '" + metric +
              ": distribution over the cases' noenhanced\nset xlabel '" + metric +
              "' noenhanced\nset ylabel 'cases'\nset grid\nset style fill transparent solid 0.45 "
              "noborder\n"
              "set key top right noenhanced\nplot ";
    for (std::size_t k = 0; k < sweeps.size(); ++k) {
      std::string text;
      char line[48];
      // counts per bin, written by us: gnuplot draws boxes
      std::vector<int> counts(kBins + 1, 0);
      for (double v : sweeps[k].metrics[m].values) {
        if (!std::isfinite(v)) continue;
        counts[std::min<int>(kBins, static_cast<int>((v - lo) / width))]++;
      }
      for (int b = 0; b <= kBins; ++b) {
        std::snprintf(line, sizeof line, "%.9g %d\n", lo + (b + 0.5) * width, counts[b]);
        text += line;
      }
      const std::string name = metric + "_" + std::to_string(k) + ".dat";
      data.push_back({name, text});
      char width_text[32];
      std::snprintf(width_text, sizeof width_text, "%.9g", width);
      script += (k ? ", '" : "'") + name + "' using 1:2:(" + width_text + ") with boxes lc rgb '" +
                colours[k % 4] + "' title '" + sweeps[k].sweep + "'";
    }
    script += "\nset output\n";
  }
  return plot::RunGnuplotJob(dir, script, data, outputs);
}

}  // namespace pneumarm::sweep
