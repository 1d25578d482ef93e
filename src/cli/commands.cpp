#include "commands.hpp"

namespace pneumarm::cli {

void BuildApp(CLI::App& app, Runner& run) {
  app.description(
      "pneumarm: simulation, reproduction and deployment of the parameterized PVA control "
      "of the first joint of a 5-DOF pneumatic cylindrical robot");
  app.require_subcommand(1);
  app.set_version_flag("--version", "pneumarm 0.1.0");
  RegisterInertia(app, run);
  RegisterUrdf(app, run);
  RegisterRun(app, run);
  RegisterReproduce(app, run);
  RegisterGains(app, run);
  RegisterLinearize(app, run);
  RegisterEmulate(app, run);
  RegisterDeploy(app, run);
  RegisterRender(app, run);
  RegisterIdentify(app, run);
  RegisterSweep(app, run);
  RegisterCalibrate(app, run);
  RegisterRobustness(app, run);
  RegisterCompare(app, run);
  RegisterKeys(app, run);
}

}  // namespace pneumarm::cli
