#include "pneumarm/sweep/comparison_analysis.hpp"

#include <cmath>
#include <cstdio>
#include <limits>
#include <stdexcept>

#include "pneumarm/input_error.hpp"
#include "pneumarm/plot/gnuplot.hpp"

namespace pneumarm::sweep {
namespace {

namespace fs = std::filesystem;

std::string Format(double v) {
  if (!std::isfinite(v)) return "";
  char text[32];
  std::snprintf(text, sizeof text, "%.9g", v);
  return text;
}

nlohmann::ordered_json JsonOf(double v) {
  return std::isfinite(v) ? nlohmann::ordered_json(v) : nlohmann::ordered_json(nullptr);
}

const MetricDistribution& DistributionOf(const SweepStatistics& s, const std::string& metric) {
  for (const MetricDistribution& d : s.metrics) {
    if (d.metric == metric) return d;
  }
  throw std::out_of_range("no metric " + metric);
}

// a number for a Markdown cell with 3 significant digits
std::string Short(double v) {
  if (!std::isfinite(v)) return "-";
  char text[32];
  std::snprintf(text, sizeof text, "%.3g", v);
  return text;
}

// a law's name in gnuplot's enhanced text (its '_' not a subscript)
std::string EnhancedName(const std::string& name) {
  std::string out;
  for (char c : name) out += c == '_' ? std::string("\\_") : std::string(1, c);
  return out;
}

}  // namespace

const std::vector<std::string>& ComparedMetrics() {
  static const std::vector<std::string> metrics = {"tracking_max_mm", "tracking_avg_mm",
                                                   "steady_state_max_mm", "steady_state_avg_mm",
                                                   "chattering_v_per_s"};
  return metrics;
}

ComparisonAnalysis AnalyseComparison(const std::vector<ControllerResults>& results) {
  ComparisonAnalysis a;
  for (const ControllerResults& r : results) {
    a.labels.push_back(r.label);
    a.statistics.push_back(AnalyseSweep(r.table, r.label));
  }
  for (std::size_t i = 0; i < results.size(); ++i) {
    for (std::size_t j = 0; j < results.size(); ++j) {
      if (i == j) continue;
      for (const PairedComparison& pc : ComparePaired(results[i].table, results[i].label,
                                                      results[j].table, results[j].label)) {
        a.pairwise.push_back({results[i].label, results[j].label, pc});
      }
    }
  }
  return a;
}

const PairwiseFraction& FractionOf(const ComparisonAnalysis& analysis, const std::string& a,
                                   const std::string& b, const std::string& metric) {
  for (const PairwiseFraction& p : analysis.pairwise) {
    if (p.first == a && p.second == b && p.comparison.metric == metric) return p;
  }
  throw std::out_of_range("no pairwise fraction " + a + " below " + b + " on " + metric);
}

nlohmann::ordered_json ComparisonJson(const ComparisonSpec& c,
                                      const std::vector<ControllerResults>& results,
                                      const ComparisonAnalysis& a) {
  nlohmann::ordered_json j;
  j["comparison"] = c.name;
  j["rigs"] = c.rigs_file.filename().string();
  j["design"] = DesignName(c.rigs.design);
  j["cases"] = c.cases;
  j["sampling_seed"] = c.rigs.sampling_seed;
  j["trace_case"] = c.trace_case;
  j["interval"] = "Wilson score, 95 %, over the rigs where both ran";
  nlohmann::ordered_json controllers = nlohmann::ordered_json::array();
  for (std::size_t k = 0; k < results.size(); ++k) {
    const SweepStatistics& s = a.statistics[k];
    nlohmann::ordered_json entry;
    entry["label"] = results[k].label;
    entry["sweep"] = results[k].table.sweep;
    entry["spec_hash"] = results[k].table.hash;
    entry["cases"] = s.cases;
    entry["failed"] = s.failed;
    nlohmann::ordered_json metrics;
    for (const MetricDistribution& d : s.metrics) {
      metrics[d.metric] = {{"count", d.count},         {"mean", JsonOf(d.mean)},
                           {"min", JsonOf(d.min)},     {"p05", JsonOf(d.p05)},
                           {"median", JsonOf(d.median)}, {"p95", JsonOf(d.p95)},
                           {"max", JsonOf(d.max)}};
    }
    entry["metrics"] = metrics;
    controllers.push_back(entry);
  }
  j["controllers"] = controllers;
  nlohmann::ordered_json pairwise = nlohmann::ordered_json::array();
  for (const PairwiseFraction& p : a.pairwise) {
    pairwise.push_back({{"metric", p.comparison.metric},
                        {"a", p.first},
                        {"b", p.second},
                        {"rigs", p.comparison.pairs},
                        {"a_below_b", p.comparison.first_below},
                        {"fraction", JsonOf(p.comparison.fraction)},
                        {"low95", JsonOf(p.comparison.low95)},
                        {"high95", JsonOf(p.comparison.high95)},
                        {"median_ratio", JsonOf(p.comparison.median_ratio)}});
  }
  j["pairwise"] = pairwise;
  return j;
}

std::string DistributionsCsv(const ComparisonAnalysis& a) {
  std::string t = "controller,metric,count,failed,mean,min,p05,median,p95,max\n";
  for (std::size_t k = 0; k < a.labels.size(); ++k) {
    for (const MetricDistribution& d : a.statistics[k].metrics) {
      t += a.labels[k] + "," + d.metric + "," + std::to_string(d.count) + "," +
           std::to_string(a.statistics[k].failed) + "," + Format(d.mean) + "," + Format(d.min) +
           "," + Format(d.p05) + "," + Format(d.median) + "," + Format(d.p95) + "," +
           Format(d.max) + "\n";
    }
  }
  return t;
}

std::string PairwiseCsv(const ComparisonAnalysis& a) {
  std::string t = "metric,a,b,rigs,a_below_b,fraction,wilson_low95,wilson_high95,median_ratio\n";
  for (const PairwiseFraction& p : a.pairwise) {
    const PairedComparison& c = p.comparison;
    t += c.metric + "," + p.first + "," + p.second + "," + std::to_string(c.pairs) + "," +
         std::to_string(c.first_below) + "," + Format(c.fraction) + "," + Format(c.low95) + "," +
         Format(c.high95) + "," + Format(c.median_ratio) + "\n";
  }
  return t;
}

std::string ComparisonMarkdown(const ComparisonAnalysis& a) {
  std::string t;
  for (const std::string& metric : ComparedMetrics()) {
    t += "\n" + metric + " over the rigs:\n\n| law | rigs | failed | median | 5 % | 95 % | max |\n"
         "|---|---|---|---|---|---|---|\n";
    for (std::size_t k = 0; k < a.labels.size(); ++k) {
      const MetricDistribution& d = DistributionOf(a.statistics[k], metric);
      t += "| " + a.labels[k] + " | " + std::to_string(d.count) + " | " +
           std::to_string(a.statistics[k].failed) + " | " + Short(d.median) + " | " +
           Short(d.p05) + " | " + Short(d.p95) + " | " + Short(d.max) + " |\n";
    }
  }
  t += "\nFraction of the rigs where the row's tracking_max_mm is below the column's "
       "(95 % Wilson interval):\n\n| A below B |";
  std::string rule = "|---|";
  for (const std::string& b : a.labels) {
    t += " " + b + " |";
    rule += "---|";
  }
  t += "\n" + rule + "\n";
  for (const std::string& first : a.labels) {
    t += "| " + first + " |";
    for (const std::string& second : a.labels) {
      if (first == second) {
        t += " |";
        continue;
      }
      const PairedComparison& c = FractionOf(a, first, second, "tracking_max_mm").comparison;
      t += " " + Short(c.fraction) + " [" + Short(c.low95) + ", " + Short(c.high95) + "] |";
    }
    t += "\n";
  }
  return t;
}

std::vector<fs::path> WriteBoxPlots(const fs::path& dir, const ComparisonAnalysis& a) {
  std::vector<plot::GnuplotData> data;
  std::vector<std::string> outputs;
  std::string script;
  std::string tics;
  for (std::size_t k = 0; k < a.labels.size(); ++k) {
    tics += (k ? ", '" : "'") + a.labels[k] + "' " + std::to_string(k + 1);
  }
  for (const std::string& metric : ComparedMetrics()) {
    std::string plots;
    bool positive = true;
    for (std::size_t k = 0; k < a.labels.size(); ++k) {
      const MetricDistribution& d = DistributionOf(a.statistics[k], metric);
      if (d.count == 0) continue;  // no rig ran: an empty place on the axis
      std::string text;
      for (double v : d.values) {
        if (!std::isfinite(v)) continue;
        positive = positive && v > 0.0;
        text += Format(v) + "\n";
      }
      const std::string name = metric + "_" + std::to_string(k) + ".dat";
      data.push_back({name, text});
      plots += (plots.empty() ? "'" : ", '") + name + "' using (" + std::to_string(k + 1) +
               "):1 notitle lc rgb '#1f77b4'";
    }
    if (plots.empty()) continue;
    const std::string file = "box_" + metric + ".png";
    outputs.push_back(file);
    script += plot::GnuplotPngTerminal(900, 600);
    script += "set output '" + file + "'\nset title '" + metric + " over " +
              std::to_string(a.statistics.front().cases) +
              " sampled rigs (box: quartiles, whiskers 1.5 IQR)' noenhanced\n"
              "set ylabel '" + metric + "' noenhanced\nset grid ytics\n"
              "set style data boxplot\nset style boxplot outliers pointtype 7\n"
              "set style fill solid 0.3 border -1\nset boxwidth 0.5\nset pointsize 0.4\n"
              "set xrange [0.4:" + std::to_string(a.labels.size()) + ".6]\n"
              "set xtics (" + tics + ") noenhanced\n" +
              (positive ? "set logscale y\n" : "unset logscale y\n") + "plot " + plots +
              "\nset output\n";
  }
  if (outputs.empty()) return {};
  return plot::RunGnuplotJob(dir, script, data, outputs);
}

void WriteErrorTraces(const fs::path& file, const std::string& title,
                      const std::vector<ErrorTrace>& traces) {
  plot::Figure figure;
  figure.file = file.filename().string();
  figure.title = title;
  figure.title_enhanced = false;
  figure.rows = static_cast<int>(traces.size());
  figure.height_px = 120 + 260 * figure.rows;
  for (const ErrorTrace& t : traces) {
    if (t.t_s.size() != t.e_mm.size()) {
      throw InputError("WriteErrorTraces: " + t.label +
                       " has times and errors of different lengths");
    }
    plot::Curve curve{EnhancedName(t.label), plot::kStyleBlue, {}};
    for (std::size_t i : plot::MinMaxDecimation(t.e_mm, plot::kMaxPointsPerCurve)) {
      curve.points.emplace_back(t.t_s[i], t.e_mm[i]);
    }
    figure.panels.push_back({EnhancedName(t.label) + ": e = y_d - y", "e [mm]", {curve}, 0.0});
  }
  if (!figure.HasData()) throw InputError(file.string() + ": no finite error to plot");
  plot::DrawFigures(file.parent_path().empty() ? fs::path(".") : file.parent_path(), {figure});
}

}  // namespace pneumarm::sweep
