// pneumarm calibrate: fits the rig profile's unknowns to the two 134 kg rows of Table 3
// and writes it (config/robot_rig.yaml).

#include <cstdio>
#include <fstream>
#include <iostream>
#include <sstream>

#include "commands.hpp"
#include "output_options.hpp"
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
    // CRS2 over 500 evaluations (3000 runs, about 10 min on 2 cores) wrote the shipped
    // profile; BOBYQA stops after about 50 on the rough objective
    int max_evaluations = 500;
    std::string unknowns = "static-ratio";
    // 3: the roughness of a fine scan of the valve conductance falls from 0.019 (sd) at
    // one seed to 0.015 at three and 0.014 at five (docs/sensitivity.md, "The rig
    // objective's roughness"): three take most of what five give, at 3/5 of the cost
    int seeds = 3;
    std::string algorithm = "crs2";
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "calibrate",
      "Fit the rig profile: five physical unknowns (flow gain scale, Coulomb friction, "
      "static/Coulomb ratio or valve hysteresis, loop delay, true valve dead zone) within "
      "their bounds to the two 134 kg rows of Table 3 only (NLopt BOBYQA, CRS2 or MLSL; each "
      "evaluation's runs in parallel, averaged over fixed noise seeds), and write the profile "
      "with comments recording the fit");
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
  cmd->callback([opt, &run] {
    run = [opt] {
      // the output (its default included) before anything is read or fitted
      config::CheckOutput(OutputOf("calibrate", "--out"), opt->out);
      const std::filesystem::path base = opt->robot.empty() ? config::DataPath("config/robot.yaml")
                                                            : std::filesystem::path(opt->robot);
      const std::filesystem::path dir = opt->experiments.empty()
                                            ? config::DataPath("config/experiments")
                                            : std::filesystem::path(opt->experiments);
      std::vector<experiment::ExperimentSpec> specs;
      for (const char* name : {"mass_134_ppva.yaml", "mass_134_spva.yaml"}) {
        specs.push_back(experiment::LoadExperiment(dir / name));
        experiment::ApplyRobotProfile(base, &specs.back());
        if (specs.back().mass_case != "134") {
          throw InputError((dir / name).string() + ": calibration needs mass case 134, found '" +
                           specs.back().mass_case + "'");
        }
      }
      const spec::RobotProfile base_profile = spec::ReadRobotProfile(base);
      const experiment::PaperTable3 paper =
          experiment::LoadPaperTable3(config::DataPath(experiment::kPaperTable3RelativePath));
      const std::vector<identify::CalibrationUnknown> unknowns =
          opt->unknowns == "hysteresis" ? identify::RigUnknownsWithHysteresis()
                                        : identify::RigUnknowns();
      // the output is checked before the work starts
      { config::AtomicFile probe(opt->out); }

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
        for (std::size_t i = 0; i < unknowns.size(); ++i) {
          std::fprintf(stderr, "%s=%.4g ", unknowns[i].name.c_str(), e.values[i]);
        }
        std::fprintf(stderr, "J=%.4f (best %.4f) %.1f s\n", e.objective, best.objective,
                     e.wall_s);
      };
      const identify::CalibrationResult result =
          identify::Calibrate(specs, unknowns, paper, options);
      const pneumatics::ActuatorParams fitted =
          identify::ApplyUnknowns(specs.front().pneumatics, unknowns, result.best.values);
      std::ostringstream command;
      command << "pneumarm calibrate --max-evaluations " << opt->max_evaluations;
      if (opt->unknowns != "static-ratio") command << " --unknowns " << opt->unknowns;
      command << " --seeds " << opt->seeds;
      command << " --algorithm " << opt->algorithm;
      command << " --out " << opt->out;
      const std::string text =
          identify::RigProfileText(base_profile, unknowns, fitted, result, command.str());
      config::AtomicFile out(opt->out);
      out.stream() << text;
      out.Commit();
      std::printf("%d evaluations (%s); best objective %.4f; wrote %s\n", result.evaluations,
                  result.stop_reason.c_str(), result.best.objective, opt->out.c_str());
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
