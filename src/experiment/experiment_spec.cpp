#include "pneumarm/experiment/experiment_spec.hpp"

#include <cstdio>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/spec_checks.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/sweep_file.hpp"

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

bool IsPluginParameter(const std::string& path) {
  const std::string prefix = kPluginParameters;
  return path.size() > prefix.size() && path.compare(0, prefix.size(), prefix) == 0;
}

ExperimentSpec WithValues(const ExperimentSpec& base, const KeyValues& set) {
  spec::ExperimentFile document = base.document;
  bool plugin_parameters = false;
  // the experiment's own keys first: one may name another robot profile
  for (const KeyValue& kv : set.values) {
    if (spec::IsRobotPath(kv.path)) continue;
    if (!IsPluginParameter(kv.path)) {
      spec::SetField(document, kv.path, kv.value, set.origin);
      continue;
    }
    // a plugin's parameter: into a copy of the file's params mapping (the base's is
    // shared), read against the library's declaration when the run is resolved below
    spec::RawYaml& params = document.controller.params;
    if (!plugin_parameters) {
      params.node = params.node.IsDefined() ? YAML::Clone(params.node)
                                            : YAML::Node(YAML::NodeType::Map);
    }
    if (!params.node.IsMap()) {
      throw InputError(set.origin + ": " + kv.path + ": the file's controller.params is no "
                       "mapping");
    }
    params.node[kv.path.substr(std::string(kPluginParameters).size())] = kv.value;
    plugin_parameters = true;
  }
  const std::filesystem::path robot_file = document.robot == base.document.robot
                                               ? base.robot_file
                                               : spec::RobotFileOf(document, base.file);
  spec::RobotProfile profile =
      robot_file == base.robot_file ? base.profile : spec::ReadRobotProfile(robot_file);
  bool robot_keys = false;
  for (const KeyValue& kv : set.values) {
    if (!spec::IsRobotPath(kv.path)) continue;
    // each value checked against its declaration, naming set.origin; a key that
    // follows another while absent (spec::Follows) follows it as in the file
    spec::SetField(profile, spec::PathInFile(kv.path), kv.value,
                   set.origin + " (robot " + robot_file.string() + ")");
    robot_keys = true;
  }
  // the checks across keys, as the reader makes them
  if (robot_keys) spec::Validate(profile, set.origin + " (robot " + robot_file.string() + ")");
  if (!plugin_parameters) return MakeExperimentSpec(document, base.file, profile, robot_file);
  try {
    return MakeExperimentSpec(document, base.file, profile, robot_file);
  } catch (const InputError& e) {
    // the plugin's reader names the file and controller.params.<name>: and the values'
    throw InputError(set.origin + ": " + e.what());
  }
}

ExperimentSpec ReadExperimentSpec(const std::filesystem::path& file, const KeyValues& set) {
  YamlSection root = YamlSection::LoadFile(file);
  const spec::ExperimentFile doc = spec::ReadExperimentFile(root);
  const std::filesystem::path robot_file = spec::RobotFileOf(doc, file);
  ExperimentSpec spec =
      MakeExperimentSpec(doc, file, spec::ReadRobotProfile(robot_file), robot_file);
  if (!set.values.empty()) spec = WithValues(spec, set);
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

ExperimentSpec LoadExperiment(const std::filesystem::path& file, const KeyValues& set) {
  ExperimentSpec spec = ReadExperimentSpec(file, set);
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
