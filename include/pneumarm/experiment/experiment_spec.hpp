#pragma once
// Experiment files (config/experiments/*.yaml) loaded into runs: the schema's reading and
// resolving (spec/experiment_spec.hpp, no model compiled), the bound of the run's log
// (io/hw/run_log.hpp), and, for runs in simulation, the checks against the compiled MJCF
// (sim/spec_checks.hpp). Every bad value is an InputError naming the file and the key.

#include <filesystem>
#include <functional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pneumarm/spec/experiment_spec.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/robot_profile.hpp"

namespace pneumarm::experiment {

// the run and its parts are the schema's
using spec::ExperimentSpec;
using spec::PrbsExcitation;
using spec::PrbsSegments;
using spec::CycleSpecOf;
using spec::kMaxStepsPerPeriod;
using control::ControllerKind;
using control::ControllerName;
using control::ValveScheduleAt;
using control::ValveScheduleSegment;

// the run `file` and `robot` describe (spec::ResolveExperiment) with its duration
// within the log's memory; compiles nothing
ExperimentSpec MakeExperimentSpec(const spec::ExperimentFile& file,
                                  const std::filesystem::path& origin,
                                  const spec::RobotProfile& robot,
                                  const std::filesystem::path& robot_file);

// values for keys of a run (spec/field_paths.hpp): robot profile keys as robot.<key>
using spec::KeyValue;
using spec::KeyValues;

// `base` (read from files) with `set` applied, the run of its files with those keys
// written: the one implementation of "a key path gets a value". Each value is read by
// the one reader (spec::SetField: the key's type and declared range), the experiment's
// keys first (one may name another robot profile, which is then read), then the robot
// keys on base's profile, in memory (a key whose absence means "as another",
// dead_zone_negative_fraction, follows it as in a file: spec::Follows) and the checks
// across keys (spec::Validate); the run resolved again (MakeExperimentSpec). The same
// profile as the file with those keys written, read again; earlier edits of base (a
// Python setter's) kept. Compiles nothing. Throws InputError naming set.origin and the
// key: a path that is no key of the schema, a value the reader refuses
// A path controller.params.<name> sets a plugin controller's parameter: written into
// the file's controller.params mapping and read, when the run is resolved, against the
// declaration the plugin's library holds (name, unit, range: no key of the schema), as
// the file's own value would be; refused as there for an undeclared name, a value out of
// the declared range, or a controller that is no plugin.
ExperimentSpec WithValues(const ExperimentSpec& base, const KeyValues& set);

// the prefix of a plugin controller's parameters' paths, and whether `path` is one
inline constexpr const char* kPluginParameters = "controller.params.";
bool IsPluginParameter(const std::string& path);

// reads an experiment file and the robot profile it names into a run, checked in every
// way that needs no model: what a controller on hardware loads (no MJCF opened); `set`
// applied (WithValues); the keys it sets but does not use are reported on stderr
// (ReportUnusedKeys)
ExperimentSpec ReadExperimentSpec(const std::filesystem::path& file, const KeyValues& set = {});

// prints spec.unused_keys (the keys set in its files that the run does not read) to
// stderr, one warning each; the loaders above and below call it
void ReportUnusedKeys(const ExperimentSpec& spec);

// the checks of `spec` against its compiled MJCF (sim::CheckAgainstModel): compiles
// spec.model_file
void CheckAgainstModel(const ExperimentSpec& spec);

// ReadExperimentSpec and CheckAgainstModel: what a run in simulation loads
ExperimentSpec LoadExperiment(const std::filesystem::path& file, const KeyValues& set = {});

// the content of the robot file an experiment names, given its resolved path
using RobotTreeSource = std::function<YAML::Node(const std::filesystem::path& robot_file)>;

// the same from YAML already parsed: `experiment` is the content of `file`, which names
// it in messages and resolves its relative paths; `robot_tree` gives the content of the
// robot file; validated exactly as from files
ExperimentSpec LoadExperiment(const std::filesystem::path& file, const YAML::Node& experiment,
                              const RobotTreeSource& robot_tree);

// the run resolved again on another robot profile (e.g. config/robot_rig.yaml): the
// experiment's own keys kept; throws InputError naming file and key
void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec);

}  // namespace pneumarm::experiment
