#pragma once
// The paper's reproduction in one call: the eight Table 3 runs (four mass cases x SPVA,
// PPVA) and the extra PPVA scheduled on MuJoCo's inertia, in parallel over the cores,
// then Table 3 beside the paper's numbers, the claims, and Figs. 4-9; and `pneumarm
// reproduce` as one sequence for every front end (Reproduce): the output folder, a second
// robot profile beside each experiment's own, further outputs (the video).

#include <cstdint>
#include <filesystem>
#include <functional>
#include <optional>
#include <string>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/experiment/plots.hpp"
#include "pneumarm/experiment/table3_report.hpp"

namespace pneumarm::experiment {

struct ReproductionOptions {
  std::filesystem::path experiments_dir;  // holds the files below
  std::vector<std::string> experiment_files = {
      "variable_ppva.yaml",  "variable_spva.yaml",  "mass_86_5_ppva.yaml",
      "mass_86_5_spva.yaml", "mass_134_ppva.yaml",  "mass_134_spva.yaml",
      "mass_180_5_ppva.yaml", "mass_180_5_spva.yaml", "variable_ppva_mujoco.yaml"};
  unsigned jobs = 0;  // worker threads; 0: one per core
  // another robot profile for every run (e.g. config/robot_rig.yaml); empty: each
  // experiment's own (config/robot.yaml)
  std::filesystem::path robot_file;
  // keys set in every run (`reproduce --set`, WithValues), on robot_file's profile too
  KeyValues set;
  // noise seeds of the paper's eight runs: each run at its experiment's own seed s and at
  // s + 1, ..., s + seeds - 1 (NoiseSeeds); every run independent and deterministic. The
  // other runs, the logs and the figures are the first seed's
  int seeds = 1;
};

// the noise seeds `pneumarm reproduce` and the Python reproduce() run when not told: 10,
// the floor for a spread; the seed standard deviations of the Table 3 steady-state figures
// are 2-14 % of their means (docs/results.md), so one seed says little
inline constexpr int kDefaultReproductionSeeds = 10;

// the run seeds of `count` noise seeds counted from `first` (an experiment's own seed, 1
// in the shipped files): first, first + 1, ..., first + count - 1; fixed, so the same
// command twice gives the same figures; throws InputError for count < 1
std::vector<std::uint64_t> NoiseSeeds(int count, std::uint64_t first = 1);

struct Reproduction {
  std::vector<ExperimentSpec> specs;  // in the order of experiment_files
  RunSet logs;                        // by (mass case, controller)
  MetricsByRun paper_runs;            // the eight runs of Table 3 (at the first seed)
  // the eight at every seed: element k at seed offset k (paper_runs_by_seed[0] is
  // paper_runs), and the run seeds of the first spec
  MetricsBySeed paper_runs_by_seed;
  std::vector<std::uint64_t> seeds;
  MetricsByRun extra_runs;            // the others
  double wall_time_s = 0.0;           // simulation time of all runs, wall clock
};

// loads every spec first (so bad input fails before any run), then runs them, the
// paper's eight at every seed
Reproduction RunReproduction(const ReproductionOptions& options);

// writes into `dir`: runs/<name>/{log.csv,metrics.json}, table3.csv, table3.json (the
// first seed), table3_seeds.csv, table3_seeds.json (over the seeds), extra_runs.json,
// report.txt (FormatReproductionReport) and figures/*.png
void WriteReproduction(const std::filesystem::path& dir, const Reproduction& r,
                       const PaperTable3& paper);

// a further output of a reproduction, made from its runs (the video of one run, which
// render/ makes: render::ReproductionVideo): `check` refuses its settings before any
// run, `write` writes it into the output folder (its staging folder `dir`) after them
struct ReproductionOutput {
  std::function<void(const std::filesystem::path& dir)> check;
  std::function<void(const std::filesystem::path& dir, const Reproduction& r)> write;
};

// what `pneumarm reproduce` is asked
struct ReproduceRequest {
  ReproductionOptions options;  // the experiments and the jobs (robot_file: see below)
  // the folder WriteReproduction fills (staged, replaced when complete); none: nothing
  // is written
  std::optional<std::filesystem::path> out;
  std::string out_option = "--out";  // the option that gave `out`, for messages
  // also the eight (every file of options) on this profile, written to out/rig/, with
  // out/profiles.txt comparing the two; empty: not
  std::filesystem::path robot_file;
  std::string robot_option = "--robot";  // the option that gave `robot_file`
  std::vector<ReproductionOutput> outputs;  // written into `out` (required with any)
  // further files written into `out` with the rest: how it was made (the command line's
  // set.yaml); refused without `out`
  config::FolderRecords records;
};

struct ReproduceResult {
  PaperTable3 paper;               // the paper's Table 3 (kPaperTable3RelativePath)
  Reproduction nominal;            // the runs on each experiment's own profile
  std::string report;              // FormatTable3Report of `nominal`
  std::optional<Reproduction> rig;  // the runs on robot_file
  std::string rig_report;          // FormatTable3Report of `rig`
  std::string comparison;          // out/profiles.txt: FormatProfileComparison
};

// the paper's table read, every input and output checked (the folder staged, each
// experiment built on robot_file, each further output's check) before any run; then the
// runs, on robot_file too, and the folder written and put in place. Throws InputError
// naming the option or the file; a stop signal (config/interruption.hpp) throws
// config::Interrupted and leaves no folder
ReproduceResult Reproduce(const ReproduceRequest& request);

// the text report: FormatTable3Report of the first seed, then, for more than one seed,
// FormatTable3OverSeeds
std::string FormatReproductionReport(const Reproduction& r, const PaperTable3& paper);

}  // namespace pneumarm::experiment
