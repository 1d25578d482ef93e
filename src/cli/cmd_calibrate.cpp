// pneumarm calibrate: fits the rig profile's unknowns to the two 134 kg rows of Table 3
// and writes it (config/robot_rig.yaml).

#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <iostream>
#include <optional>
#include <sstream>

#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "output_options.hpp"
#include "set_option.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/identify/calibration.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::cli {

void RegisterCalibrate(CLI::App& app, Runner& run) {
  struct Options {
    std::string out = "config/robot_rig.yaml";
    std::string robot;
    std::string experiments;
    // CRS2 over 200 evaluations of the two free unknowns (its population is 30) wrote
    // the shipped profile; BOBYQA stops after about 50 on the rough objective
    int max_evaluations = 200;
    std::string unknowns = "static-ratio";
    // 3: the roughness of a fine scan of the valve conductance falls from 0.019 (sd) at
    // one seed to 0.015 at three and 0.014 at five (docs/sensitivity.md, "The rig
    // objective's roughness"): three take most of what five give, at 3/5 of the cost
    int seeds = 3;
    std::string algorithm = "crs2";
    // the free unknowns only (flow gain scale and true dead zone by default), the
    // loop delay and the dry friction held (identify::RigFixedUnknowns)
    bool fit_all = false;
    // the unknowns held (--fix), comma-separated; empty: the default set where the
    // unknowns have it (identify::RigFixedUnknowns); "none": fit all
    std::string fix;
    // a robot profile the held unknowns' values are read from (identify::StatedFromProfile)
    std::string fixed_values;
    // 9 points over each unknown's bounds: steps of 1/8 of the box, fine enough to see
    // where the objective leaves the roughness, at 9 x 5 evaluations
    int profile_points = 9;
    // 10 seeds for the roughness and the fitted point's Table 3 rows
    int report_seeds = 10;
    std::string report;
    SetOption set;  // --set KEY=VALUE over both experiments and the base profile
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the rig profile to the two 134 kg rows of Table 3 only: the unknowns Table 3 "
      "pins (flow gain scale, true valve dead zone) within their bounds, the loop delay and "
      "the dry friction held at stated values (--fix, --fixed-values; --fit-all: all five; "
      "NLopt BOBYQA, CRS2 or MLSL; each evaluation's runs in parallel, averaged over fixed "
      "noise seeds); then each unknown's identifiability (the objective sliced over its "
      "bounds, the range within the objective's roughness along the slice, the verdict and "
      "whether holding or fitting it agrees) and the 134 kg rows over --report-seeds seeds; "
      "writes the "
      "profile with comments recording all of it");
  AddOutputOption(cmd, "--out", opt->out,
                  "Rig profile to write (replaced when complete; it replaces only a rig profile "
                  "pneumarm calibrate wrote, never config/robot.yaml)")
      ->capture_default_str();
  cmd->add_option("--robot", opt->robot,
                  "Base profile the unknowns are applied to (default: the installed "
                  "config/robot.yaml)")
      ->check(CLI::ExistingFile);
  cmd->add_option("--experiments", opt->experiments,
                  "Folder holding mass_134_ppva.yaml and mass_134_spva.yaml (default: the "
                  "installed config/experiments)")
      ->check(CLI::ExistingDirectory);
  cmd->add_option("--max-evaluations", opt->max_evaluations,
                  "NLopt's budget of objective evaluations (two 60 s runs per seed each)")
      ->check(CLI::Range(12, 5000))
      ->capture_default_str();
  cmd->add_option("--unknowns", opt->unknowns,
                  "The fifth unknown besides flow gain scale, Coulomb friction, loop delay and "
                  "true dead zone: static-ratio (the static/Coulomb friction ratio) or "
                  "hysteresis (the valve's play before the spool; F_s/F_c keeps the base's)")
      ->check(CLI::IsMember({"static-ratio", "hysteresis"}))
      ->capture_default_str();
  cmd->add_option("--seeds", opt->seeds,
                  "Noise seeds each evaluation averages its objective over: run seeds 1..N "
                  "(1 is the experiments' own); each costs two more runs")
      ->check(CLI::Range(1, 10))
      ->capture_default_str();
  cmd->add_option("--algorithm", opt->algorithm,
                  "NLopt's search: crs2 (GN_CRS2_LM, global, seeded), bobyqa (LN_BOBYQA, "
                  "local, from the starts) or mlsl (G_MLSL_LDS with LN_BOBYQA local "
                  "searches)")
      ->check(CLI::IsMember({"bobyqa", "crs2", "mlsl"}))
      ->capture_default_str();
  cmd->add_flag("--fit-all", opt->fit_all,
                "Fit all five unknowns (as --fix none); by default the loop delay and the dry "
                "friction (F_c, F_s/F_c), which Table 3 does not pin (the identifiability "
                "profile), are held at stated values (1.8 ms, 25 N, 1.6) and only the others "
                "fitted");
  cmd->add_option("--fix", opt->fix,
                  "The unknowns held at stated values instead of fitted, comma-separated "
                  "(names as in the identifiability table), none (as --fit-all) or all (no "
                  "search: the identifiability of the stated point, for example a profile "
                  "given by --fixed-values); default loop_delay_s,coulomb_n,"
                  "static_to_coulomb_ratio, where the unknowns have them. The identifiability "
                  "profile says whether each choice agrees with what Table 3 pins")
      ->excludes("--fit-all");
  cmd->add_option("--fixed-values", opt->fixed_values,
                  "Robot profile the held unknowns' values are read from (for example one "
                  "pneumarm identify wrote from the rig's logs); default: the stated values of "
                  "the default set (1.8 ms, 25 N, 1.6), each with its source")
      ->check(CLI::ExistingFile);
  cmd->add_option("--profile-points", opt->profile_points,
                  "Identifiability: evaluations of the objective over each unknown's bounds, "
                  "the others held at the fit (0: no profile)")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            const int n = std::atoi(text.c_str());
            if (text != std::to_string(n) || n == 1 || n < 0 || n > 50) {
              return "0 (no profile) or 2 to 50 points, got '" + text + "'";
            }
            return "";
          },
          "0|2..50"))
      ->capture_default_str();
  cmd->add_option("--report-seeds", opt->report_seeds,
                  "Noise seeds the fitted point is evaluated at for the seed noise (the least "
                  "roughness of an identifiability slice) and its Table 3 rows (mean and sd)")
      ->check(CLI::Range(2, 100))
      ->capture_default_str();
  AddOutputOption(cmd, "--report", opt->report,
                  "Also write the fit, the roughness, each unknown's profile and identifiable "
                  "range, and the 134 kg rows over the report's seeds as JSON to this file");
  AddSetOption(cmd, opt->set);
  cmd->callback([opt, &run] {
    run = [opt] {
      const experiment::KeyValues set = opt->set.Values();
      // the output (its default included) before anything is read or fitted
      config::CheckOutput(OutputOf("calibrate", "--out"), opt->out);
      if (!opt->report.empty()) config::CheckOutput(OutputOf("calibrate", "--report"), opt->report);
      const std::filesystem::path base = opt->robot.empty() ? config::DataPath("config/robot.yaml")
                                                            : std::filesystem::path(opt->robot);
      const std::filesystem::path dir = opt->experiments.empty()
                                            ? config::DataPath("config/experiments")
                                            : std::filesystem::path(opt->experiments);
      std::vector<experiment::ExperimentSpec> specs;
      for (const char* name : {"mass_134_ppva.yaml", "mass_134_spva.yaml"}) {
        specs.push_back(experiment::LoadExperiment(dir / name));
        experiment::ApplyRobotProfile(base, &specs.back());
        // the values on each experiment and the base profile, checked as a run's are
        if (!set.values.empty()) {
          specs.back() = experiment::WithValues(specs.back(), set);
          experiment::CheckAgainstModel(specs.back());
        }
        if (specs.back().mass_case != "134") {
          throw InputError((dir / name).string() + ": calibration needs mass case 134, found '" +
                           specs.back().mass_case + "'");
        }
      }
      // the base profile with the values set (the profile both runs are on)
      const spec::RobotProfile base_profile = specs.front().profile;
      const experiment::PaperTable3 paper =
          experiment::LoadPaperTable3(config::DataPath(experiment::kPaperTable3RelativePath));
      const std::vector<identify::CalibrationUnknown> unknowns =
          opt->unknowns == "hysteresis" ? identify::RigUnknownsWithHysteresis()
                                        : identify::RigUnknowns();
      // the held set: --fix's names, or the loop delay and the dry friction where the set
      // has them; their values stated in the code or read from --fixed-values
      std::vector<std::string> names;
      if (opt->fix.empty()) {
        for (const identify::FixedUnknown& f : identify::RigFixedUnknowns()) {
          for (const identify::CalibrationUnknown& u : unknowns) {
            if (u.name == f.name) names.push_back(f.name);
          }
        }
      } else if (opt->fix == "all") {
        for (const identify::CalibrationUnknown& u : unknowns) names.push_back(u.name);
      } else if (opt->fix != "none") {
        std::istringstream list(opt->fix);
        for (std::string name; std::getline(list, name, ',');) names.push_back(name);
      }
      if (opt->fit_all) names.clear();
      const std::vector<identify::FixedUnknown> stated =
          opt->fixed_values.empty()
              ? identify::RigFixedUnknowns()
              : identify::StatedFromProfile(
                    unknowns, spec::ReadRobotProfile(opt->fixed_values).pneumatics,
                    specs.front().pneumatics, opt->fixed_values);
      const std::vector<identify::FixedUnknown> fixed =
          identify::SelectFixed(unknowns, names, stated);

      const std::vector<identify::CalibrationUnknown> free = identify::FreeUnknowns(unknowns, fixed);
      std::vector<experiment::ExperimentSpec> held = specs;
      for (experiment::ExperimentSpec& s : held) {
        s.pneumatics = identify::ApplyFixed(s.pneumatics, fixed);
      }
      // the outputs are checked before the work starts
      { config::AtomicFile probe(opt->out); }
      if (!opt->report.empty()) { config::AtomicFile probe(opt->report); }

      identify::CalibrationOptions options;
      options.max_evaluations = opt->max_evaluations;
      options.seeds = opt->seeds;
      // --algorithm is one of the names (CLI11 checked it)
      for (const identify::SearchAlgorithm a :
           {identify::SearchAlgorithm::kBobyqa, identify::SearchAlgorithm::kCrs2,
            identify::SearchAlgorithm::kMlslBobyqa}) {
        if (identify::SearchAlgorithmName(a) == opt->algorithm) options.algorithm = a;
      }
      options.progress = [&](const identify::Evaluation& e, const identify::Evaluation& best) {
        std::fprintf(stderr, "[%3d/%d] ", e.index, opt->max_evaluations);
        for (std::size_t i = 0; i < free.size(); ++i) {
          std::fprintf(stderr, "%s=%.4g ", free[i].name.c_str(), e.values[i]);
        }
        std::fprintf(stderr, "J=%.4f (best %.4f) %.1f s\n", e.objective, best.objective,
                     e.wall_s);
      };
      const identify::CalibrationResult result =
          identify::Calibrate(held, free, paper, options);
      const std::vector<double> values = identify::MergeValues(unknowns, fixed, result.best.values);
      const pneumatics::ActuatorParams fitted =
          identify::ApplyUnknowns(specs.front().pneumatics, unknowns, values);
      std::ostringstream command;
      command << "pneumarm calibrate --max-evaluations " << opt->max_evaluations;
      if (opt->unknowns != "static-ratio") command << " --unknowns " << opt->unknowns;
      if (opt->fit_all) command << " --fit-all";
      if (!opt->fix.empty()) command << " --fix " << opt->fix;
      if (!opt->fixed_values.empty()) command << " --fixed-values " << opt->fixed_values;
      command << " --seeds " << opt->seeds;
      command << " --algorithm " << opt->algorithm;
      if (opt->profile_points != 9) command << " --profile-points " << opt->profile_points;
      if (opt->report_seeds != 10) command << " --report-seeds " << opt->report_seeds;
      command << " --out " << opt->out;
      // --set recorded in the profile's command line (its output is no folder)
      for (const std::string& kv : opt->set.given) command << " " << kSetFlag << " '" << kv << "'";
      std::optional<identify::IdentifiabilityReport> report;
      if (opt->profile_points > 0) {
        report = identify::ProfileIdentifiability(
            specs, unknowns, fixed, values, paper,
            experiment::NoiseSeeds(opt->seeds, result.first_seed),
            experiment::NoiseSeeds(opt->report_seeds, result.first_seed), opt->profile_points,
            [](const std::string& line) { std::fprintf(stderr, "%s\n", line.c_str()); });
      }
      const std::string text = identify::RigProfileText(base_profile, free, fitted, result,
                                                        command.str(), fixed,
                                                        report ? &*report : nullptr);
      config::AtomicFile out(opt->out);
      out.stream() << text;
      out.Commit();
      if (!opt->report.empty()) {
        config::AtomicFile json(opt->report);
        json.stream() << identify::CalibrationReportJson(free, fixed, result,
                                                         report ? &*report : nullptr, paper,
                                                         command.str())
                             .dump(2)
                      << "\n";
        json.Commit();
      }
      if (report) std::cout << identify::FormatIdentifiability(*report, paper);
      std::printf("%d evaluations (%s); best objective %.4f; wrote %s\n", result.evaluations,
                  result.stop_reason.c_str(), result.best.objective, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
