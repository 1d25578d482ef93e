#pragma once
// The paper's reproduction in one call: the eight Table 3 runs (four mass cases x SPVA,
// PPVA) and the extra PPVA scheduled on MuJoCo's inertia, in parallel over the cores,
// then Table 3 beside the paper's numbers, the claims, and Figs. 4-9.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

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
};

struct Reproduction {
  std::vector<ExperimentSpec> specs;  // in the order of experiment_files
  RunSet logs;                        // by (mass case, controller)
  MetricsByRun paper_runs;            // the eight runs of Table 3
  MetricsByRun extra_runs;            // the others
  double wall_time_s = 0.0;           // simulation time of all runs, wall clock
};

// loads every spec first (so bad input fails before any run), then runs them
Reproduction RunReproduction(const ReproductionOptions& options);

// writes into `dir`: runs/<name>/{log.csv,metrics.json}, table3.csv, table3.json,
// extra_runs.json, report.txt (the text of FormatTable3Report) and figures/*.png
void WriteReproduction(const std::filesystem::path& dir, const Reproduction& r,
                       const PaperTable3& paper);

}  // namespace pneumarm::experiment
