#include "pneumarm/experiment/experiment_spec.hpp"

#include <cstdio>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/spec_checks.hpp"

namespace pneumarm::experiment {
namespace {

using config::YamlSection;

YamlSection TopLevel(const YAML::Node& node, const std::filesystem::path& file) {
  if (!node.IsMap()) throw InputError(file.string() + ": expected a mapping at the top level");
  return YamlSection(node, file.string(), "");
}

}  // namespace

ExperimentSpec MakeExperimentSpec(const spec::ExperimentFile& file,
                                  const std::filesystem::path& origin,
                                  const spec::RobotProfile& robot,
                                  const std::filesystem::path& robot_file) {
  const std::string problem = io::LogDurationProblem(file.duration_s, file.control_period_s);
  if (!problem.empty()) throw InputError(origin.string() + ": duration_s: " + problem);
  return spec::ResolveExperiment(file, origin, robot, robot_file);
}

ExperimentSpec ReadExperimentSpec(const std::filesystem::path& file) {
  YamlSection root = YamlSection::LoadFile(file);
  const spec::ExperimentFile doc = spec::ReadExperimentFile(root);
  const std::filesystem::path robot_file = spec::RobotFileOf(doc, file);
  ExperimentSpec spec =
      MakeExperimentSpec(doc, file, spec::ReadRobotProfile(robot_file), robot_file);
  ReportUnusedKeys(spec);
  return spec;
}

void ReportUnusedKeys(const ExperimentSpec& spec) {
  for (const std::string& message : spec.unused_keys) {
    std::fprintf(stderr, "pneumarm: warning: %s\n", message.c_str());
  }
}

void CheckAgainstModel(const ExperimentSpec& spec) {
  const sim::Model model = sim::Model::LoadXml(spec.model_file);
  sim::CheckAgainstModel(spec, model.get());
}

ExperimentSpec LoadExperiment(const std::filesystem::path& file) {
  ExperimentSpec spec = ReadExperimentSpec(file);
  CheckAgainstModel(spec);
  return spec;
}

ExperimentSpec LoadExperiment(const std::filesystem::path& file, const YAML::Node& experiment,
                              const RobotTreeSource& robot_tree) {
  YamlSection root = TopLevel(experiment, file);
  const spec::ExperimentFile doc = spec::ReadExperimentFile(root);
  const std::filesystem::path robot_file = spec::RobotFileOf(doc, file);
  YamlSection robot = TopLevel(robot_tree(robot_file), robot_file);
  ExperimentSpec spec =
      MakeExperimentSpec(doc, file, spec::ReadRobotProfile(robot), robot_file);
  ReportUnusedKeys(spec);
  CheckAgainstModel(spec);
  return spec;
}

void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec) {
  *spec = MakeExperimentSpec(spec->document, spec->file, spec::ReadRobotProfile(robot_file),
                             robot_file);
  ReportUnusedKeys(*spec);
}

}  // namespace pneumarm::experiment
