#include "pneumarm/render/reproduction_video.hpp"

#include <memory>
#include <optional>

#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/render/run_video.hpp"

namespace pneumarm::render {

experiment::ReproductionOutput ReproductionVideo(const std::filesystem::path& experiments_dir,
                                                 const std::string& option) {
  // what the check found, for the write: the run's model
  auto model = std::make_shared<std::optional<sim::ArmModel>>();
  const experiment::RunKey key{"variable", "ppva"};
  const std::filesystem::path file = experiments_dir / "variable_ppva.yaml";
  experiment::ReproductionOutput video;
  video.check = [model, key, file, option](const std::filesystem::path& dir) {
    const experiment::ExperimentSpec spec = experiment::LoadExperiment(file);
    if (spec.mass_case != key.mass_case ||
        experiment::ControllerName(spec.controller) != key.controller) {
      throw InputError(file.string() + ": " + option +
                       " renders the variable-mass PPVA run, but this file holds mass case '" +
                       spec.mass_case + "' with controller " +
                       experiment::ControllerName(spec.controller));
    }
    model->emplace(experiment::BuildArmModel(spec));
    RenderOptions options;
    options.out = dir / "variable_ppva.mp4";
    CheckRenderOptions(options, **model, ".mp4");
  };
  video.write = [model, key](const std::filesystem::path& dir, const experiment::Reproduction& r) {
    RenderOptions options;
    options.out = dir / "variable_ppva.mp4";
    RenderVideo(options, r.logs.at(key), **model, key.controller);
  };
  return video;
}

}  // namespace pneumarm::render
