#pragma once
// Table 3 of the paper beside ours: the paper's numbers (config/reference/
// paper_table3.csv), our eight runs written as DIR/table3.csv and DIR/table3.json, a
// text table "ours / paper" per column, and the paper's claims checked on our numbers.
// Runs beyond the paper's eight (e.g. "ppva_mujoco") go to a file of their own.

#include <cstdint>
#include <filesystem>
#include <map>
#include <optional>
#include <string>
#include <vector>

#include <nlohmann/json_fwd.hpp>

#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/experiment/run_key.hpp"

namespace pneumarm::experiment {

// one row of the paper's Table 3 (experiments on the real robot) [mm]
struct PaperTable3Row {
  RunKey key;
  double steady_state_max_mm = 0.0;
  double steady_state_avg_mm = 0.0;
  double tracking_max_mm = 0.0;
  double tracking_avg_mm = 0.0;
};

// the paper's Table 3: the eight rows, in the file's order
struct PaperTable3 {
  std::vector<PaperTable3Row> rows;

  // the row of `key`, or null
  const PaperTable3Row* Find(const RunKey& key) const;
};

// where the paper's Table 3 lies inside the data folder (config::DataPath)
inline constexpr const char* kPaperTable3RelativePath = "config/reference/paper_table3.csv";

// reads paper_table3.csv ('#' lines are comments; header mass_case, controller,
// steady_state_max_mm, steady_state_avg_mm, tracking_max_mm, tracking_avg_mm); throws
// InputError naming the file and line unless it holds exactly the eight runs of
// PaperRunKeys() with finite non-negative numbers
PaperTable3 LoadPaperTable3(const std::filesystem::path& csv);

// metrics per run
using MetricsByRun = std::map<RunKey, RunMetrics>;

// "nearly the same": every error column of two runs within this relative difference,
// |a - b| / max(a, b) <= 0.25; the paper's own 134 kg rows differ by at most 17 %
// (steady-state max 0.57 vs 0.69 mm) and its 180.5 kg rows, called significantly
// different, by 58-62 % in steady state
inline constexpr double kNearlySameRelative = 0.25;

// one claim of the paper checked on a set of numbers
struct ClaimCheck {
  std::string claim;       // what the paper says, and where
  std::string definition;  // how it is evaluated
  std::optional<bool> ours;   // on our numbers; empty when a run is missing
  std::optional<bool> paper;  // on the paper's numbers; empty when not tabulated
  std::string detail;      // our numbers that decided it
};

// the paper's claims: PPVA steady-state error (mean) below SPVA's at 180.5 kg and with
// variable mass (5.3); SPVA chatters more (total variation of u) than PPVA at 86.5 kg
// (5.1) and with variable mass (5.2); at 134 kg both nearly the same (5.3, DESIGN.md)
std::vector<ClaimCheck> CheckPaperClaims(const MetricsByRun& ours, const PaperTable3& paper);

// `mass_case` as table3.json spells it: 86.5, 134, 180.5 as numbers, else the text
nlohmann::ordered_json MassCaseJson(const std::string& mass_case);

// the rows of table3.json for the paper's runs present in `ours`, in the paper's order
nlohmann::ordered_json Table3Json(const MetricsByRun& ours);

// writes DIR/table3.csv and DIR/table3.json (atomically) from the paper's runs in
// `ours`, in the paper's order; throws InputError for a run that is not one
// of the paper's eight (those belong in WriteExtraRuns)
void WriteTable3(const std::filesystem::path& dir, const MetricsByRun& ours);

// the text report: one line per paper run, "ours / paper" per column, chattering and
// u's power share above 10 Hz (ours only: the paper gives none), then PASS/MISS per
// claim; missing runs show as "-"
std::string FormatTable3Report(const MetricsByRun& ours, const PaperTable3& paper);

// two robot profiles beside the paper: per paper run and error column "nominal / other
// / paper", the `calibration_rows` marked with '*'; then, over the other (held-out)
// rows, each profile's prediction error per column (mean and worst |ours - paper| /
// paper), the rows within the targets (tracking within 30 %, steady-state mean within a
// factor of 2), the SPVA/PPVA total variation of u at 86.5 kg and the largest |u|
std::string FormatProfileComparison(const MetricsByRun& nominal, const MetricsByRun& other,
                                    const PaperTable3& paper,
                                    const std::vector<RunKey>& calibration_rows,
                                    const std::string& other_name);

// ---- Table 3 over noise seeds ---------------------------------------------------------

// the paper's runs at each noise seed: element k holds the runs at the k-th seed
using MetricsBySeed = std::vector<MetricsByRun>;

// the sample mean and standard deviation (n - 1) of one figure over the seeds that
// define it (NaN figures left out); sd is NaN for fewer than two
struct SeedSpread {
  double mean = 0.0;
  double sd = 0.0;
  std::size_t n = 0;  // seeds with a defined figure
};
SeedSpread SpreadOf(const std::vector<double>& values);

// the figures summarised over seeds: the four Table 3 columns, the steady state's
// starting plateau apart, the after-move mean (the profile comparison's), creep rate and window max over mean, chattering (total
// variation and the power share above 10 Hz) and max |u|, by their metrics.json names
std::vector<std::string> SeedFigureNames();

// `figure` (one of SeedFigureNames()) of `key` at every seed of `runs`, in seed order;
// NaN where a seed lacks the run
std::vector<double> FigureOverSeeds(const MetricsBySeed& runs, const RunKey& key,
                                    const std::string& figure);

// per run, every figure of SeedFigureNames() replaced by its mean over the seeds (max |u|
// by its largest), the rest as at the first seed: what the one-seed tables and the
// profile comparison show for several seeds
MetricsByRun MeanOverSeeds(const MetricsBySeed& runs);

// per claim of CheckPaperClaims, at how many of the seeds it holds on our numbers
struct ClaimOverSeeds {
  std::string claim;
  std::optional<bool> paper;  // on the paper's numbers
  std::size_t holds = 0;      // seeds where it holds
  std::size_t decided = 0;    // seeds where it could be evaluated
};
std::vector<ClaimOverSeeds> CheckPaperClaimsOverSeeds(const MetricsBySeed& runs,
                                                      const PaperTable3& paper);

// Table 3 over the seeds as JSON: {"seeds": [...], "rows": [{"mass_case", "controller",
// "<figure>": {"mean", "sd", "n", "paper"?}, ...}], "claims": [{"claim", "holds",
// "seeds", "paper"}]}; sd null for one seed
nlohmann::ordered_json Table3OverSeedsJson(const MetricsBySeed& runs,
                                           const std::vector<std::uint64_t>& seeds,
                                           const PaperTable3& paper);

// writes DIR/table3_seeds.json (Table3OverSeedsJson) and DIR/table3_seeds.csv (one row
// per run: mass_case, controller, then <figure>_mean, <figure>_sd per figure) atomically
void WriteTable3OverSeeds(const std::filesystem::path& dir, const MetricsBySeed& runs,
                          const std::vector<std::uint64_t>& seeds, const PaperTable3& paper);

// the text: per paper run "mean +- sd / paper" for the four columns, the steady state's
// max over mean (pooled, and within a window) beside the paper's pooled ratio, the
// chattering's mean +- sd; then each claim with the seeds it holds at
std::string FormatTable3OverSeeds(const MetricsBySeed& runs,
                                  const std::vector<std::uint64_t>& seeds,
                                  const PaperTable3& paper);

// writes `file` (e.g. DIR/extra_runs.json) atomically: [{"mass_case", "controller",
// ...MetricsToJson}] for runs outside the paper's eight, sorted by key
void WriteExtraRuns(const std::filesystem::path& file, const MetricsByRun& extra);

}  // namespace pneumarm::experiment
