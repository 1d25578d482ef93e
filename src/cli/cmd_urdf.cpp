// pneumarm urdf: the arm as URDF through urdfdom.

#include <iostream>

#include "commands.hpp"
#include "output_options.hpp"
#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/output_target.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/urdf_export.hpp"

namespace pneumarm::cli {

void RegisterUrdf(CLI::App& app, Runner& run) {
  struct Options {
    std::string model;
    std::string out;
  };
  auto opt = std::make_shared<Options>();
  CLI::App* cmd = app.add_subcommand(
      "urdf", "Write the arm (kinematic tree, joint axes and limits, masses and inertias) as URDF");
  AddOutputOption(cmd, "--out", opt->out, "URDF file to write")->required();
  cmd->add_option("--model", opt->model, "MJCF robot or scene (default: mjcf/cylindrical_arm.xml)")
      ->check(CLI::ExistingFile);
  cmd->callback([opt, &run] {
    run = [opt] {
      config::CheckOutput(OutputOf("urdf", "--out"), opt->out);
      const std::string file =
          opt->model.empty() ? config::DataPath("mjcf/cylindrical_arm.xml").string() : opt->model;
      const sim::Model model = sim::Model::LoadXml(file);
      sim::WriteUrdf(model.get(), "cylindrical_arm", opt->out);
      std::cout << "wrote " << opt->out << "\n";
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
