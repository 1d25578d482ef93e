#include "pneumarm/experiment/table3_report.hpp"

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <optional>
#include <sstream>
#include <stdexcept>

#include <nlohmann/json.hpp>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/csv_file.hpp"
#include "pneumarm/config/input_file.hpp"
#include "pneumarm/config/atomic_file.hpp"

namespace pneumarm::experiment {
namespace {

using Json = nlohmann::ordered_json;

const char* const kPaperHeader =
    "mass_case,controller,steady_state_max_mm,steady_state_avg_mm,tracking_max_mm,"
    "tracking_avg_mm";

// the columns of table3.csv/json after mass_case and controller
struct Column {
  const char* name;
  double RunMetrics::*ours;
  double PaperTable3Row::*paper;  // null where the paper has no number
};
const Column kColumns[] = {
    {"steady_state_max_mm", &RunMetrics::steady_state_max_mm, &PaperTable3Row::steady_state_max_mm},
    {"steady_state_avg_mm", &RunMetrics::steady_state_avg_mm, &PaperTable3Row::steady_state_avg_mm},
    {"tracking_max_mm", &RunMetrics::tracking_max_mm, &PaperTable3Row::tracking_max_mm},
    {"tracking_avg_mm", &RunMetrics::tracking_avg_mm, &PaperTable3Row::tracking_avg_mm},
    {"chattering_v_per_s", &RunMetrics::chattering_v_per_s, nullptr},
};
// the error columns, the ones "nearly the same" compares
constexpr std::size_t kErrorColumns = 4;

std::string Format(const char* format, double value) {
  if (!std::isfinite(value)) return "-";
  char buf[64];
  std::snprintf(buf, sizeof buf, format, value);
  return buf;
}

const RunMetrics* FindRun(const MetricsByRun& runs, const std::string& mass_case,
                          const std::string& controller) {
  const auto it = runs.find({mass_case, controller});
  return it == runs.end() ? nullptr : &it->second;
}

// "a < b" on two figures, empty when either is undefined
std::optional<bool> Less(double a, double b) {
  if (!std::isfinite(a) || !std::isfinite(b)) return std::nullopt;
  return a < b;
}

// the largest relative difference over the error columns of two rows (ours or the
// paper's, as `field` picks), and its column
template <typename Row>
std::optional<std::pair<double, const char*>> LargestRelativeDifference(
    const Row& a, const Row& b, double Row::*Column::*field) {
  std::pair<double, const char*> worst{0.0, kColumns[0].name};
  for (std::size_t i = 0; i < kErrorColumns; ++i) {
    const double x = a.*(kColumns[i].*field);
    const double y = b.*(kColumns[i].*field);
    if (!std::isfinite(x) || !std::isfinite(y)) return std::nullopt;
    const double scale = std::max(std::abs(x), std::abs(y));
    const double rel = scale > 0.0 ? std::abs(x - y) / scale : 0.0;
    if (rel > worst.first) worst = {rel, kColumns[i].name};
  }
  return worst;
}

ClaimCheck SteadyStateClaim(const MetricsByRun& ours, const PaperTable3& paper,
                            const std::string& mass_case) {
  ClaimCheck c;
  const std::string where = mass_case == "variable" ? "with variable mass" : "at " + mass_case + " kg";
  c.claim = "PPVA steady-state error below SPVA's " + where + " (5.3)";
  c.definition = "mean |e| over the last second of the plateaus, PPVA < SPVA";
  const RunMetrics* p = FindRun(ours, mass_case, "ppva");
  const RunMetrics* s = FindRun(ours, mass_case, "spva");
  if (p && s) {
    c.ours = Less(p->steady_state_avg_mm, s->steady_state_avg_mm);
    c.detail = "PPVA " + Format("%.3f", p->steady_state_avg_mm) + " mm vs SPVA " +
               Format("%.3f", s->steady_state_avg_mm) + " mm (max " +
               Format("%.3f", p->steady_state_max_mm) + " vs " +
               Format("%.3f", s->steady_state_max_mm) + " mm)";
  }
  const PaperTable3Row* pp = paper.Find({mass_case, "ppva"});
  const PaperTable3Row* ps = paper.Find({mass_case, "spva"});
  if (pp && ps) c.paper = pp->steady_state_avg_mm < ps->steady_state_avg_mm;
  return c;
}

ClaimCheck ChatteringClaim(const MetricsByRun& ours, const std::string& mass_case,
                           const char* section) {
  ClaimCheck c;
  const std::string where = mass_case == "variable" ? "with variable mass" : "at " + mass_case + " kg";
  c.claim = "SPVA chatters more than PPVA " + where + " (" + section + ")";
  c.definition = "total variation of u per second, SPVA > PPVA";
  const RunMetrics* p = FindRun(ours, mass_case, "ppva");
  const RunMetrics* s = FindRun(ours, mass_case, "spva");
  if (p && s) {
    c.ours = Less(p->chattering_v_per_s, s->chattering_v_per_s);
    c.detail = "SPVA " + Format("%.1f", s->chattering_v_per_s) + " V/s vs PPVA " +
               Format("%.1f", p->chattering_v_per_s) + " V/s; power above 10 Hz " +
               Format("%.3f", s->u_power_share_above_10hz) + " vs " +
               Format("%.3f", p->u_power_share_above_10hz);
  }
  return c;
}

ClaimCheck NearlySameClaim(const MetricsByRun& ours, const PaperTable3& paper) {
  ClaimCheck c;
  c.claim = "at 134 kg both controllers give nearly the same errors (5.3)";
  c.definition = "every error column within " + Format("%.0f", 100.0 * kNearlySameRelative) +
                 " %: |PPVA - SPVA| / max(PPVA, SPVA)";
  const RunMetrics* p = FindRun(ours, "134", "ppva");
  const RunMetrics* s = FindRun(ours, "134", "spva");
  if (p && s) {
    if (const auto worst = LargestRelativeDifference(*p, *s, &Column::ours)) {
      c.ours = worst->first <= kNearlySameRelative;
      c.detail = "largest difference " + Format("%.0f", 100.0 * worst->first) + " % (" +
                 worst->second + ")";
    }
  }
  const PaperTable3Row* pp = paper.Find({"134", "ppva"});
  const PaperTable3Row* ps = paper.Find({"134", "spva"});
  if (pp && ps) {
    if (const auto worst = LargestRelativeDifference(*pp, *ps, &Column::paper)) {
      c.paper = worst->first <= kNearlySameRelative;
    }
  }
  return c;
}

const char* Verdict(const std::optional<bool>& v) {
  if (!v) return "n/a";
  return *v ? "PASS" : "MISS";
}

void CheckPaperKeysOnly(const MetricsByRun& ours) {
  for (const auto& [key, metrics] : ours) {
    if (!IsPaperRun(key)) {
      throw InputError("table 3: run '" + Describe(key) +
                                  "' is not one of the paper's eight; write it with "
                                  "WriteExtraRuns");
    }
  }
}

}  // namespace

const PaperTable3Row* PaperTable3::Find(const RunKey& key) const {
  for (const PaperTable3Row& row : rows) {
    if (row.key == key) return &row;
  }
  return nullptr;
}

PaperTable3 LoadPaperTable3(const std::filesystem::path& csv) {
  const std::vector<config::CsvRecord> records = config::ParseCsv(
      config::ReadInputFile(csv, "paper's Table 3"), csv.string(), {/*comments=*/true});
  if (records.empty()) throw InputError(csv.string() + ": no header, not the paper's Table 3");
  PaperTable3 table;
  for (const config::CsvRecord& record : records) {
    const std::string where = csv.string() + ": line " + std::to_string(record.line) + ": ";
    if (&record == &records.front()) {
      if (record.text != kPaperHeader) {
        throw InputError(where + "expected the header '" + std::string(kPaperHeader) + "'");
      }
      continue;
    }
    const std::vector<std::string>& cells = record.cells;
    if (cells.size() != 6) {
      throw InputError(where + "expected 6 comma-separated fields, found " +
                       std::to_string(cells.size()));
    }
    PaperTable3Row row;
    row.key = {cells[0], cells[1]};
    if (!IsPaperRun(row.key)) {
      throw InputError(where + "'" + cells[0] + "," + cells[1] +
                       "' is not a run of Table 3 (mass_case 86.5, 134, 180.5 or variable; "
                       "controller ppva or spva)");
    }
    if (table.Find(row.key)) throw InputError(where + "the run " + Describe(row.key) + " repeats");
    for (std::size_t i = 0; i < kErrorColumns; ++i) {
      const std::string& cell = cells[i + 2];
      const std::optional<double> value = config::ParseNumber(cell);
      if (!value || !std::isfinite(*value) || *value < 0.0) {
        throw InputError(where + "'" + kColumns[i].name +
                         "' must be a non-negative number of mm, found '" + cell + "'");
      }
      row.*kColumns[i].paper = *value;
    }
    table.rows.push_back(row);
  }
  for (const RunKey& key : PaperRunKeys()) {
    if (!table.Find(key)) {
      throw InputError(csv.string() + ": the run " + Describe(key) + " is missing");
    }
  }
  return table;
}

std::vector<ClaimCheck> CheckPaperClaims(const MetricsByRun& ours, const PaperTable3& paper) {
  return {SteadyStateClaim(ours, paper, "180.5"), SteadyStateClaim(ours, paper, "variable"),
          ChatteringClaim(ours, "86.5", "5.1"), ChatteringClaim(ours, "variable", "5.2"),
          NearlySameClaim(ours, paper)};
}

Json MassCaseJson(const std::string& mass_case) {
  char* end = nullptr;
  const double value = std::strtod(mass_case.c_str(), &end);
  if (mass_case.empty() || *end != '\0' || !std::isfinite(value)) return mass_case;
  if (value == std::floor(value) && std::abs(value) < 1e15) {
    return static_cast<std::int64_t>(value);
  }
  return value;
}

Json Table3Json(const MetricsByRun& ours) {
  Json rows = Json::array();
  for (const RunKey& key : PaperRunKeys()) {
    const auto it = ours.find(key);
    if (it == ours.end()) continue;
    Json row;
    row["mass_case"] = MassCaseJson(key.mass_case);
    row["controller"] = key.controller;
    for (const Column& col : kColumns) {
      const double v = it->second.*col.ours;
      row[col.name] = std::isfinite(v) ? Json(v) : Json(nullptr);
    }
    rows.push_back(std::move(row));
  }
  return rows;
}

void WriteTable3(const std::filesystem::path& dir, const MetricsByRun& ours) {
  CheckPaperKeysOnly(ours);
  std::string csv = "mass_case,controller";
  for (const Column& col : kColumns) csv += std::string(",") + col.name;
  csv += '\n';
  for (const RunKey& key : PaperRunKeys()) {
    const auto it = ours.find(key);
    if (it == ours.end()) continue;
    csv += key.mass_case + "," + key.controller;
    for (const Column& col : kColumns) {
      const double v = it->second.*col.ours;
      // an undefined figure is an empty cell
      csv += "," + (std::isfinite(v) ? Format("%.6g", v) : std::string());
    }
    csv += '\n';
  }
  config::WriteFileAtomically(dir / "table3.csv", csv);
  config::WriteFileAtomically(dir / "table3.json", Table3Json(ours).dump(2) + "\n");
}

std::string FormatTable3Report(const MetricsByRun& ours, const PaperTable3& paper) {
  CheckPaperKeysOnly(ours);
  std::ostringstream out;
  out << "Table 3: ours / paper; errors [mm] (steady state: last 1 s of each plateau; "
         "tracking: moving segments), chattering (ours only): total variation of u [V/s] "
         "and share of u's power above 10 Hz\n";
  char line[256];
  std::snprintf(line, sizeof line, "%-9s %-5s %-13s %-13s %-13s %-13s %9s %7s\n", "mass",
                "ctrl", "ss max", "ss avg", "track max", "track avg", "chat V/s", ">10 Hz");
  out << line;
  for (const RunKey& key : PaperRunKeys()) {
    const RunMetrics* m = FindRun(ours, key.mass_case, key.controller);
    const PaperTable3Row* p = paper.Find(key);
    std::string cells[kErrorColumns];
    for (std::size_t i = 0; i < kErrorColumns; ++i) {
      cells[i] = (m ? Format("%.2f", m->*kColumns[i].ours) : "-") + " / " +
                 (p ? Format("%.2f", p->*kColumns[i].paper) : "-");
    }
    const std::string controller = ControllerLabel(key.controller);
    std::snprintf(line, sizeof line, "%-9s %-5s %-13s %-13s %-13s %-13s %9s %7s\n",
                  key.mass_case.c_str(), controller.c_str(), cells[0].c_str(), cells[1].c_str(),
                  cells[2].c_str(), cells[3].c_str(),
                  m ? Format("%.1f", m->chattering_v_per_s).c_str() : "-",
                  m ? Format("%.3f", m->u_power_share_above_10hz).c_str() : "-");
    out << line;
  }
  out << "\nSteady state split (ours; Table 3's columns pool both): the starting plateau "
         "before the first move, the plateaus after a move, and the creep rate over the "
         "latter (|slope| of e, mean over the windows) [mm, mm/s]\n";
  std::snprintf(line, sizeof line, "%-9s %-5s %9s %9s %9s %9s %11s\n", "mass", "ctrl",
                "start max", "start avg", "after max", "after avg", "creep mm/s");
  out << line;
  for (const RunKey& key : PaperRunKeys()) {
    const RunMetrics* m = FindRun(ours, key.mass_case, key.controller);
    if (m == nullptr) continue;
    std::snprintf(line, sizeof line, "%-9s %-5s %9s %9s %9s %9s %11s\n", key.mass_case.c_str(),
                  ControllerLabel(key.controller).c_str(),
                  Format("%.3f", m->starting_plateau_max_mm).c_str(),
                  Format("%.3f", m->starting_plateau_avg_mm).c_str(),
                  Format("%.3f", m->after_move_steady_state_max_mm).c_str(),
                  Format("%.3f", m->after_move_steady_state_avg_mm).c_str(),
                  Format("%.4f", m->creep_rate_mm_per_s).c_str());
    out << line;
  }
  out << "\nThe paper's claims on our numbers (and on the paper's own):\n";
  for (const ClaimCheck& c : CheckPaperClaims(ours, paper)) {
    std::snprintf(line, sizeof line, "  %-4s (paper %-4s)  ", Verdict(c.ours), Verdict(c.paper));
    out << line << c.claim << "\n      " << c.definition;
    if (!c.detail.empty()) out << ": " << c.detail;
    out << "\n";
  }
  return out.str();
}

std::string FormatProfileComparison(const MetricsByRun& nominal, const MetricsByRun& other,
                                    const PaperTable3& paper,
                                    const std::vector<RunKey>& calibration_rows,
                                    const std::string& other_name) {
  CheckPaperKeysOnly(nominal);
  CheckPaperKeysOnly(other);
  auto calibration = [&](const RunKey& key) {
    return std::find(calibration_rows.begin(), calibration_rows.end(), key) !=
           calibration_rows.end();
  };
  std::ostringstream out;
  out << "Table 3, nominal / " << other_name << " / paper [mm]; * = calibration row (fitted), "
      << "the others are predictions\n";
  char line[320];
  std::snprintf(line, sizeof line, "%-10s %-5s %-20s %-20s %-20s %-20s\n", "mass", "ctrl",
                "ss max", "ss avg", "track max", "track avg");
  out << line;
  const MetricsByRun* profiles[2] = {&nominal, &other};
  // per profile and column: sum and worst of the held-out relative errors
  double sum[2][kErrorColumns] = {};
  double worst[2][kErrorColumns] = {};
  int held_out = 0;
  int within[2][2] = {};  // [profile][tracking both within 30 %, ss mean within 2x]
  for (const RunKey& key : PaperRunKeys()) {
    const PaperTable3Row* p = paper.Find(key);
    const RunMetrics* m[2] = {FindRun(nominal, key.mass_case, key.controller),
                              FindRun(other, key.mass_case, key.controller)};
    std::string cells[kErrorColumns];
    for (std::size_t i = 0; i < kErrorColumns; ++i) {
      cells[i] = (m[0] ? Format("%.2f", m[0]->*kColumns[i].ours) : "-") + " / " +
                 (m[1] ? Format("%.2f", m[1]->*kColumns[i].ours) : "-") + " / " +
                 (p ? Format("%.2f", p->*kColumns[i].paper) : "-");
    }
    const std::string mass = key.mass_case + (calibration(key) ? " *" : "");
    std::snprintf(line, sizeof line, "%-10s %-5s %-20s %-20s %-20s %-20s\n", mass.c_str(),
                  ControllerLabel(key.controller).c_str(), cells[0].c_str(), cells[1].c_str(),
                  cells[2].c_str(), cells[3].c_str());
    out << line;
    if (calibration(key) || p == nullptr || m[0] == nullptr || m[1] == nullptr) continue;
    ++held_out;
    for (int k = 0; k < 2; ++k) {
      double rel[kErrorColumns];
      for (std::size_t i = 0; i < kErrorColumns; ++i) {
        rel[i] = std::fabs(m[k]->*kColumns[i].ours - p->*kColumns[i].paper) / p->*kColumns[i].paper;
        sum[k][i] += rel[i];
        worst[k][i] = std::max(worst[k][i], rel[i]);
      }
      if (rel[2] <= 0.3 && rel[3] <= 0.3) ++within[k][0];
      const double ss_ratio = m[k]->steady_state_avg_mm / p->steady_state_avg_mm;
      if (ss_ratio >= 0.5 && ss_ratio <= 2.0) ++within[k][1];
    }
  }
  out << "\nHeld-out prediction error over the " << held_out
      << " rows without '*', |ours - paper| / paper, mean (worst):\n";
  const std::string names[2] = {"nominal", other_name};
  for (int k = 0; k < 2; ++k) {
    std::snprintf(line, sizeof line, "  %-10s", names[k].c_str());
    out << line;
    for (std::size_t i = 0; i < kErrorColumns; ++i) {
      const double mean = held_out > 0 ? sum[k][i] / held_out : NAN;
      out << "  " << kColumns[i].name << " " << Format("%.0f", 100.0 * mean) << " % ("
          << Format("%.0f", 100.0 * worst[k][i]) << " %)";
    }
    out << "\n             rows with both tracking columns within 30 %: " << within[k][0]
        << " of " << held_out << "; steady-state mean within a factor of 2: " << within[k][1]
        << " of " << held_out << "\n";
  }
  out << "\nAfter-move steady state, mean |e| [mm], and creep rate [mm/s], nominal / "
      << other_name << " (the paper does not split its steady-state columns):\n";
  std::snprintf(line, sizeof line, "%-10s %-5s %-20s %-20s\n", "mass", "ctrl", "after-move avg",
                "creep mm/s");
  out << line;
  for (const RunKey& key : PaperRunKeys()) {
    const RunMetrics* m[2] = {FindRun(nominal, key.mass_case, key.controller),
                              FindRun(other, key.mass_case, key.controller)};
    const std::string after =
        (m[0] ? Format("%.3f", m[0]->after_move_steady_state_avg_mm) : "-") + " / " +
        (m[1] ? Format("%.3f", m[1]->after_move_steady_state_avg_mm) : "-");
    const std::string creep = (m[0] ? Format("%.4f", m[0]->creep_rate_mm_per_s) : "-") + " / " +
                              (m[1] ? Format("%.4f", m[1]->creep_rate_mm_per_s) : "-");
    const std::string mass = key.mass_case + (calibration(key) ? " *" : "");
    std::snprintf(line, sizeof line, "%-10s %-5s %-20s %-20s\n", mass.c_str(),
                  ControllerLabel(key.controller).c_str(), after.c_str(), creep.c_str());
    out << line;
  }
  out << "\nSPVA / PPVA total variation of u at 86.5 kg (paper: 'much more severe'), and the "
         "largest |u| of the eight runs (paper: no saturation of the -5..+5 V valve):\n";
  for (int k = 0; k < 2; ++k) {
    const RunMetrics* s = FindRun(*profiles[k], "86.5", "spva");
    const RunMetrics* pp = FindRun(*profiles[k], "86.5", "ppva");
    double u_max = 0.0;
    for (const auto& entry : *profiles[k]) u_max = std::max(u_max, entry.second.u_max_abs_v);
    const std::string ratio = s && pp && pp->chattering_v_per_s > 0.0
                                  ? Format("%.2f", s->chattering_v_per_s / pp->chattering_v_per_s)
                                  : std::string("-");
    std::snprintf(line, sizeof line, "  %-10s %s; max |u| %s V\n", names[k].c_str(),
                  ratio.c_str(), Format("%.2f", u_max).c_str());
    out << line;
  }
  return out.str();
}

namespace {

// the figures summarised over seeds, with the paper's column where it has one
struct SeedFigure {
  const char* name;
  double RunMetrics::*ours;
  double PaperTable3Row::*paper;
};
const SeedFigure kSeedFigures[] = {
    {"steady_state_max_mm", &RunMetrics::steady_state_max_mm, &PaperTable3Row::steady_state_max_mm},
    {"steady_state_avg_mm", &RunMetrics::steady_state_avg_mm, &PaperTable3Row::steady_state_avg_mm},
    {"tracking_max_mm", &RunMetrics::tracking_max_mm, &PaperTable3Row::tracking_max_mm},
    {"tracking_avg_mm", &RunMetrics::tracking_avg_mm, &PaperTable3Row::tracking_avg_mm},
    {"starting_plateau_avg_mm", &RunMetrics::starting_plateau_avg_mm, nullptr},
    {"after_move_steady_state_avg_mm", &RunMetrics::after_move_steady_state_avg_mm, nullptr},
    {"creep_rate_mm_per_s", &RunMetrics::creep_rate_mm_per_s, nullptr},
    {"window_max_over_mean", &RunMetrics::window_max_over_mean, nullptr},
    {"chattering_v_per_s", &RunMetrics::chattering_v_per_s, nullptr},
    {"u_power_share_above_10hz", &RunMetrics::u_power_share_above_10hz, nullptr},
    {"u_max_abs_v", &RunMetrics::u_max_abs_v, nullptr},
};

const SeedFigure& FindSeedFigure(const std::string& name) {
  for (const SeedFigure& f : kSeedFigures) {
    if (name == f.name) return f;
  }
  throw InputError("table 3 over seeds: no figure '" + name + "'");
}

SeedSpread SpreadAt(const MetricsBySeed& runs, const RunKey& key, const SeedFigure& f) {
  return SpreadOf(FigureOverSeeds(runs, key, f.name));
}

Json NumberOrNull(double v) { return std::isfinite(v) ? Json(v) : Json(nullptr); }

// "mean +- sd", "-" where undefined
std::string MeanSd(const SeedSpread& s, const char* format) {
  if (s.n == 0) return "-";
  return Format(format, s.mean) + (s.n > 1 ? " +- " + Format(format, s.sd) : std::string());
}

}  // namespace

SeedSpread SpreadOf(const std::vector<double>& values) {
  SeedSpread s;
  double sum = 0.0;
  for (double v : values) {
    if (!std::isfinite(v)) continue;
    sum += v;
    ++s.n;
  }
  if (s.n == 0) return {NAN, NAN, 0};
  s.mean = sum / static_cast<double>(s.n);
  double squares = 0.0;
  for (double v : values) {
    if (std::isfinite(v)) squares += (v - s.mean) * (v - s.mean);
  }
  s.sd = s.n > 1 ? std::sqrt(squares / static_cast<double>(s.n - 1)) : NAN;
  return s;
}

std::vector<std::string> SeedFigureNames() {
  std::vector<std::string> names;
  for (const SeedFigure& f : kSeedFigures) names.emplace_back(f.name);
  return names;
}

std::vector<double> FigureOverSeeds(const MetricsBySeed& runs, const RunKey& key,
                                    const std::string& figure) {
  const SeedFigure& f = FindSeedFigure(figure);
  std::vector<double> values;
  for (const MetricsByRun& at_seed : runs) {
    const auto it = at_seed.find(key);
    values.push_back(it == at_seed.end() ? NAN : it->second.*f.ours);
  }
  return values;
}

MetricsByRun MeanOverSeeds(const MetricsBySeed& runs) {
  if (runs.empty()) return {};
  MetricsByRun mean = runs.front();
  for (auto& [key, metrics] : mean) {
    for (const SeedFigure& f : kSeedFigures) {
      const std::vector<double> values = FigureOverSeeds(runs, key, f.name);
      if (f.ours == &RunMetrics::u_max_abs_v) {
        double largest = NAN;
        for (double v : values) {
          if (std::isfinite(v) && !(v <= largest)) largest = v;
        }
        metrics.*f.ours = largest;
      } else {
        metrics.*f.ours = SpreadOf(values).mean;
      }
    }
  }
  return mean;
}

std::vector<ClaimOverSeeds> CheckPaperClaimsOverSeeds(const MetricsBySeed& runs,
                                                      const PaperTable3& paper) {
  std::vector<ClaimOverSeeds> out;
  for (std::size_t k = 0; k < runs.size(); ++k) {
    const std::vector<ClaimCheck> checks = CheckPaperClaims(runs[k], paper);
    if (out.empty()) {
      for (const ClaimCheck& c : checks) out.push_back({c.claim, c.paper, 0, 0});
    }
    for (std::size_t i = 0; i < checks.size(); ++i) {
      if (!checks[i].ours) continue;
      ++out[i].decided;
      if (*checks[i].ours) ++out[i].holds;
    }
  }
  return out;
}

Json Table3OverSeedsJson(const MetricsBySeed& runs, const std::vector<std::uint64_t>& seeds,
                         const PaperTable3& paper) {
  Json j;
  j["seeds"] = seeds;
  Json rows = Json::array();
  for (const RunKey& key : PaperRunKeys()) {
    bool present = false;
    for (const MetricsByRun& at_seed : runs) present = present || at_seed.count(key) > 0;
    if (!present) continue;
    const PaperTable3Row* p = paper.Find(key);
    Json row;
    row["mass_case"] = MassCaseJson(key.mass_case);
    row["controller"] = key.controller;
    for (const SeedFigure& f : kSeedFigures) {
      const SeedSpread s = SpreadAt(runs, key, f);
      Json cell;
      cell["mean"] = NumberOrNull(s.mean);
      cell["sd"] = NumberOrNull(s.sd);
      cell["n"] = s.n;
      if (f.paper != nullptr && p != nullptr) cell["paper"] = p->*f.paper;
      row[f.name] = std::move(cell);
    }
    rows.push_back(std::move(row));
  }
  j["rows"] = std::move(rows);
  Json claims = Json::array();
  for (const ClaimOverSeeds& c : CheckPaperClaimsOverSeeds(runs, paper)) {
    Json jc;
    jc["claim"] = c.claim;
    jc["holds"] = c.holds;
    jc["seeds"] = c.decided;
    jc["paper"] = c.paper ? Json(*c.paper) : Json(nullptr);
    claims.push_back(std::move(jc));
  }
  j["claims"] = std::move(claims);
  return j;
}

void WriteTable3OverSeeds(const std::filesystem::path& dir, const MetricsBySeed& runs,
                          const std::vector<std::uint64_t>& seeds, const PaperTable3& paper) {
  for (const MetricsByRun& at_seed : runs) CheckPaperKeysOnly(at_seed);
  std::string csv = "mass_case,controller";
  for (const SeedFigure& f : kSeedFigures) {
    csv += std::string(",") + f.name + "_mean," + f.name + "_sd";
  }
  csv += '\n';
  for (const RunKey& key : PaperRunKeys()) {
    bool present = false;
    for (const MetricsByRun& at_seed : runs) present = present || at_seed.count(key) > 0;
    if (!present) continue;
    csv += key.mass_case + "," + key.controller;
    for (const SeedFigure& f : kSeedFigures) {
      const SeedSpread s = SpreadAt(runs, key, f);
      csv += "," + (std::isfinite(s.mean) ? Format("%.6g", s.mean) : std::string()) + "," +
             (std::isfinite(s.sd) ? Format("%.6g", s.sd) : std::string());
    }
    csv += '\n';
  }
  config::WriteFileAtomically(dir / "table3_seeds.csv", csv);
  config::WriteFileAtomically(dir / "table3_seeds.json",
                              Table3OverSeedsJson(runs, seeds, paper).dump(2) + "\n");
}

std::string FormatTable3OverSeeds(const MetricsBySeed& runs,
                                  const std::vector<std::uint64_t>& seeds,
                                  const PaperTable3& paper) {
  for (const MetricsByRun& at_seed : runs) CheckPaperKeysOnly(at_seed);
  std::ostringstream out;
  out << "Table 3 over " << seeds.size() << " noise seed(s) (run seeds";
  for (std::uint64_t s : seeds) out << " " << s;
  out << "): ours mean +- sd / paper [mm]; ss max/mean: pooled (ours / paper) and within a "
         "window (ours; 1 is a frozen offset); chattering [V/s]\n";
  char line[400];
  std::snprintf(line, sizeof line, "%-9s %-5s %-19s %-19s %-19s %-19s %-11s %-14s %s\n", "mass",
                "ctrl", "ss max", "ss avg", "track max", "track avg", "ss max/avg",
                "window max/avg", "chat V/s");
  out << line;
  for (const RunKey& key : PaperRunKeys()) {
    const PaperTable3Row* p = paper.Find(key);
    std::string cells[kErrorColumns];
    SeedSpread spread[kErrorColumns];
    for (std::size_t i = 0; i < kErrorColumns; ++i) {
      spread[i] = SpreadAt(runs, key, kSeedFigures[i]);
      cells[i] = MeanSd(spread[i], "%.2f") + " / " +
                 (p ? Format("%.2f", p->*kSeedFigures[i].paper) : "-");
    }
    const std::string ratio =
        Format("%.2f", spread[0].mean / spread[1].mean) + " / " +
        (p && p->steady_state_avg_mm > 0.0
             ? Format("%.2f", p->steady_state_max_mm / p->steady_state_avg_mm)
             : "-");
    const std::string window = MeanSd(SpreadAt(runs, key, FindSeedFigure("window_max_over_mean")), "%.2f");
    const std::string chattering =
        MeanSd(SpreadAt(runs, key, FindSeedFigure("chattering_v_per_s")), "%.1f");
    std::snprintf(line, sizeof line, "%-9s %-5s %-19s %-19s %-19s %-19s %-11s %-14s %s\n",
                  key.mass_case.c_str(), ControllerLabel(key.controller).c_str(),
                  cells[0].c_str(), cells[1].c_str(), cells[2].c_str(), cells[3].c_str(),
                  ratio.c_str(), window.c_str(), chattering.c_str());
    out << line;
  }
  out << "\nThe paper's claims over the seeds (PASS at k of n seeds on our numbers):\n";
  for (const ClaimOverSeeds& c : CheckPaperClaimsOverSeeds(runs, paper)) {
    std::snprintf(line, sizeof line, "  %2zu of %-2zu (paper %-4s)  ", c.holds, c.decided,
                  Verdict(c.paper));
    out << line << c.claim << "\n";
  }
  return out.str();
}

void WriteExtraRuns(const std::filesystem::path& file, const MetricsByRun& extra) {
  Json runs = Json::array();
  for (const auto& [key, metrics] : extra) {
    Json run;
    run["mass_case"] = MassCaseJson(key.mass_case);
    run["controller"] = key.controller;
    const Json figures = MetricsToJson(metrics);
    for (const auto& [name, value] : figures.items()) run[name] = value;
    runs.push_back(std::move(run));
  }
  config::WriteFileAtomically(file, runs.dump(2) + "\n");
}

}  // namespace pneumarm::experiment
