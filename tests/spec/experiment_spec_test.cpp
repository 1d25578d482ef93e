#include "pneumarm/spec/experiment_spec.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <string>

#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/yaml_writer.hpp"

namespace pneumarm::spec {
namespace {

const std::string kExperiments = std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/";

ExperimentFile Read(const std::string& text, const std::string& origin) {
  config::YamlSection root = config::YamlSection::LoadString(text, origin);
  return ReadExperimentFile(root);
}

// every numeric key of an experiment, tried with the values no run has: each is refused
// naming its path, or lies within the key's declared range (documented acceptance)
TEST(ExperimentFileRanges, EveryNumericKeyRefusesWhatNoRunHasNamingItself) {
  const double kTried[] = {0.0, -1.0, 1e-300, 1e300, std::numeric_limits<double>::quiet_NaN(),
                           std::numeric_limits<double>::infinity()};
  int numeric = 0;
  for (const FlatField& f : Flatten(ExperimentFile{})) {
    if (f.kind != FieldKind::kNumber && f.kind != FieldKind::kInteger &&
        f.kind != FieldKind::kSeed) {
      continue;
    }
    ++numeric;
    for (const double value : kTried) {
      ExperimentFile e;
      const bool inside = value >= f.key.min && value <= f.key.max;
      YAML::Node node(RoundTripNumber(value));
      if (std::isnan(value)) node = YAML::Node(".nan");
      if (std::isinf(value)) node = YAML::Node(".inf");
      try {
        SetField(e, f.path, node, "exp.yaml");
        EXPECT_TRUE(inside) << f.path << " accepted " << value;
      } catch (const InputError& err) {
        EXPECT_FALSE(inside && f.kind == FieldKind::kNumber) << f.path << ": " << err.what();
        EXPECT_NE(std::string(err.what()).find("exp.yaml: " + f.path + ": "), std::string::npos)
            << err.what();
      }
    }
    EXPECT_LT(f.key.max, 1e300) << f.path;
    EXPECT_GT(std::string(f.key.range_reason).size(), 5u) << f.path << " has no reason";
  }
  EXPECT_GT(numeric, 15);
}

// the shipped experiments as the one writer writes them read back as the same document
TEST(ExperimentFile, ShippedExperimentsWriteReadWriteByteIdentical) {
  int files = 0;
  for (const auto& entry : std::filesystem::directory_iterator(kExperiments)) {
    if (entry.path().extension() != ".yaml") continue;
    ++files;
    config::YamlSection root = config::YamlSection::LoadFile(entry.path());
    const ExperimentFile read = ReadExperimentFile(root);
    const std::string first = WriteYaml(read, {"written by a test"});
    const ExperimentFile back = Read(first, entry.path().string());
    EXPECT_EQ(WriteYaml(back, {"written by a test"}), first) << entry.path();
    for (std::size_t i = 0; i < Flatten(read).size(); ++i) {
      EXPECT_EQ(Flatten(back)[i].value, Flatten(read)[i].value) << Flatten(read)[i].path;
    }
  }
  EXPECT_GE(files, 12);
}

// reading and resolving an experiment opens no model: a model file that does not exist
// is no error until a run in simulation checks against it
TEST(ExperimentFile, ResolvingCompilesNoModel) {
  const ExperimentFile f = Read(
      "model: /nonexistent/scene.xml\nduration_s: 2\ncontroller: {type: spva}\n", "/tmp/e.yaml");
  const ExperimentSpec spec =
      ResolveExperiment(f, "/tmp/e.yaml", RobotProfile{}, "/tmp/robot.yaml");
  EXPECT_EQ(spec.model_file, std::filesystem::path("/nonexistent/scene.xml"));
  EXPECT_EQ(spec.controller, ControllerKind::kSpva);
  EXPECT_EQ(spec.pva.differentiator.period_s, spec.control_period_s);
}

// keys only an open-loop run uses are refused under a feedback controller, not ignored
TEST(ExperimentFile, OpenLoopKeysUnderAFeedbackControllerAreRefused) {
  const ExperimentFile f = Read(
      "controller: {type: ppva, schedule: [{t_begin_s: 0, t_end_s: 1, u_v: 1}]}\n", "e.yaml");
  try {
    ResolveExperiment(f, "e.yaml", RobotProfile{}, "robot.yaml");
    FAIL() << "a schedule under ppva was accepted";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("e.yaml: controller.schedule: only a controller of type "
                                         "open_loop"),
              std::string::npos)
        << e.what();
  }
}

// the message resolving `text` (read from `origin`) is refused with, or "" if accepted
std::string Refusal(const std::string& text, const std::string& origin) {
  try {
    ResolveExperiment(Read(text, origin), origin, RobotProfile{}, "robot.yaml");
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

// a plugin's library is found relative to the experiment's folder, and its parameters
// are read against the declarations the library holds, defaults where absent
TEST(ExperimentFile, PluginLibraryRelativeToTheFileAndItsParamsAsDeclared) {
  const std::filesystem::path library(PNEUMARM_EXAMPLE_PLUGIN);
  const std::string origin = (library.parent_path() / "sub" / "e.yaml").string();
  const ExperimentFile f = Read("controller:\n  type: plugin\n  library: ../" +
                                    library.filename().string() +
                                    "\n  params: {feedforward_scale: 0.5}\n",
                                origin);
  const ExperimentSpec spec = ResolveExperiment(f, origin, RobotProfile{}, "robot.yaml");
  EXPECT_EQ(spec.controller, ControllerKind::kPlugin);
  EXPECT_EQ(std::filesystem::path(spec.plugin.library), library.lexically_normal());
  EXPECT_EQ(spec.plugin.params, (std::vector<double>{1.0, 0.5}));
  EXPECT_EQ(CycleSpecOf(spec).plugin.params, spec.plugin.params);
  // written and read back as the same document
  const std::string written = WriteYaml(f, {});
  EXPECT_EQ(WriteYaml(Read(written, origin), {}), written);
}

// each refusal names the file and the key, before any run
TEST(ExperimentFile, PluginRefusalsNameTheFileAndTheKey) {
  const std::string lib = PNEUMARM_EXAMPLE_PLUGIN;
  const std::string head = "controller:\n  type: plugin\n";
  const std::pair<std::string, std::string> cases[] = {
      {head, "e.yaml: controller.library: a controller of type plugin needs its shared library"},
      {head + "  library: /nonexistent/lib.so\n",
       "e.yaml: controller.library: /nonexistent/lib.so: no such controller plugin"},
      {head + "  library: " + PNEUMARM_TEST_PLUGIN_NO_ENTRY + "\n",
       "e.yaml: controller.library: " + std::string(PNEUMARM_TEST_PLUGIN_NO_ENTRY) +
           ": no entry point pneumarm_controller_plugin"},
      {head + "  library: " + PNEUMARM_TEST_PLUGIN_OTHER_ABI + "\n",
       "e.yaml: controller.library: " + std::string(PNEUMARM_TEST_PLUGIN_OTHER_ABI) +
           ": built for the plugin ABI version 2, this pneumarm loads version 1"},
      {head + "  library: " + lib + "\n  params: {gain_scale: 4.5}\n",
       "e.yaml: controller.params.gain_scale: expected a number in [0.25, 4] - (the range plugin "
       "'pva_ff_example' declares), got 4.5"},
      {head + "  library: " + lib + "\n  params: {gain: 1}\n",
       "e.yaml: controller.params.gain: unknown key"},
      {head + "  library: " + lib + "\n  params: [1, 2]\n",
       "e.yaml: controller.params: expected a mapping"},
      {head + "  library: " + PNEUMARM_TEST_PLUGIN_REFUSING + "\n",
       "e.yaml: controller: " + std::string(PNEUMARM_TEST_PLUGIN_REFUSING) +
           ": plugin 'refusing' refused its settings: period_s 0.001800 s is not the 1 s"},
      {"controller:\n  type: ppva\n  library: " + lib + "\n",
       "e.yaml: controller.library: only a controller of type plugin loads a library"},
      {"controller:\n  type: ppva\n  params: {gain_scale: 1}\n",
       "e.yaml: controller.params: only a controller of type plugin reads params"},
  };
  for (const auto& [text, expected] : cases) {
    const std::string message = Refusal(text, "e.yaml");
    EXPECT_EQ(message.rfind(expected, 0), 0u) << text << "\n -> " << message;
  }
}

}  // namespace
}  // namespace pneumarm::spec
