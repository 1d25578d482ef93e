// --set over the one table of the commands that take it (src/cli/set_option.cpp): the
// table is what the program registers, each command whose output is a folder writes
// DIR/set.yaml with the one record's text for the values given, a command without a folder
// says where its values go instead, and every command refuses a bad value before any
// work, exit code 2, naming the key and its range.

#include <gtest/gtest.h>

#include <yaml-cpp/yaml.h>

#include <cctype>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "../support/run_command.hpp"
#include "cli/commands.hpp"
#include "cli/output_options.hpp"
#include "cli/set_option.hpp"

namespace pneumarm::cli {
namespace {

namespace fs = std::filesystem;

using pneumarm::testing::ReadText;
using pneumarm::testing::RunPneumarm;

const std::string kSource = PNEUMARM_SOURCE_DIR;

// the commands of the program that register --set, by CommandPath
std::set<std::string> CommandsWithSet(const CLI::App* app) {
  std::set<std::string> found;
  for (const CLI::App* sub : app->get_subcommands([](const CLI::App*) { return true; })) {
    for (const CLI::Option* opt : sub->get_options()) {
      if (opt->check_name(kSetFlag)) found.insert(CommandPath(sub));
    }
    for (const std::string& c : CommandsWithSet(sub)) found.insert(c);
  }
  return found;
}

TEST(SetOption, TheTableIsWhatTheProgramRegisters) {
  CLI::App app;
  Runner run;
  BuildApp(app, run);
  std::set<std::string> table;
  for (const SetCommand& c : SetCommands()) {
    EXPECT_TRUE(table.insert(c.command).second) << c.command << ": twice in the table";
    // a folder is one of the command's output folders; no folder says where instead
    if (c.folder != nullptr) {
      EXPECT_EQ(OutputOf(c.command, c.folder).shape, config::OutputShape::kFolder) << c.command;
      EXPECT_EQ(c.elsewhere, nullptr) << c.command;
    } else {
      ASSERT_NE(c.elsewhere, nullptr) << c.command;
      EXPECT_GT(std::string(c.elsewhere).size(), 20u) << c.command;
      for (const config::OutputOption& o : OutputOptions()) {
        EXPECT_FALSE(o.command == c.command && o.shape == config::OutputShape::kFolder)
            << c.command << " " << o.flag << ": a folder, so its set.yaml belongs there";
      }
    }
  }
  EXPECT_EQ(CommandsWithSet(&app), table);
  // the commands that read an experiment or a profile take it
  for (const char* c : {"run", "render", "deploy", "emulate", "reproduce", "sweep", "compare",
                        "robustness", "calibrate"}) {
    EXPECT_EQ(table.count(c), 1u) << c;
  }
  EXPECT_THROW(SetCommandOf("urdf"), std::logic_error);
}

// the record names the command, its input and the values as given, parsed back
TEST(SetOption, TheRecordHoldsTheCommandTheInputAndTheValues) {
  SetOption set{"run", {"seed=7", "robot.pneumatics.valve.dead_zone_fraction=0.06"}};
  const config::FolderRecords records = set.Records("exp.yaml");
  ASSERT_EQ(records.size(), 1u);
  EXPECT_EQ(records[0].first, kSetRecordFile);
  const YAML::Node back = YAML::Load(records[0].second);
  EXPECT_EQ(back["command"].as<std::string>(), "run");
  EXPECT_EQ(back["input"].as<std::string>(), "exp.yaml");
  EXPECT_EQ(back["set"]["seed"].as<int>(), 7);
  EXPECT_EQ(back["set"]["robot.pneumatics.valve.dead_zone_fraction"].as<double>(), 0.06);
  // the same values, the same text but for the command and the input
  EXPECT_EQ(records[0].second, SetRecordYaml("run", "exp.yaml", set.Values()));
  EXPECT_TRUE((SetOption{"run", {}}.Records("exp.yaml").empty()));
}

// the files the commands run on: short experiments, the smoke sweep, a small comparison
struct Inputs {
  fs::path dir;          // the short experiments
  fs::path experiment;   // one of them
  fs::path comparison;   // two laws on three rigs of the smoke sweep
};

// a folder name of the running test's own: ctest runs each test in a process of its own,
// two at a time, and a folder shared by name is wiped by one while the other reads it
std::string OfThisTest(const std::string& stem) {
  const ::testing::TestInfo* info = ::testing::UnitTest::GetInstance()->current_test_info();
  std::string name = stem + "_" + info->test_suite_name() + "_" + info->name();
  for (char& ch : name) {
    if (!std::isalnum(static_cast<unsigned char>(ch))) ch = '_';
  }
  return name;
}

const Inputs& TheInputs() {
  static const Inputs inputs = [] {
    Inputs in;
    in.dir = pneumarm::testing::ShortExperiments(
        OfThisTest("set_option_experiments"),
        {"variable_ppva.yaml", "variable_spva.yaml", "mass_86_5_ppva.yaml",
         "mass_86_5_spva.yaml", "mass_134_ppva.yaml", "mass_134_spva.yaml",
         "mass_180_5_ppva.yaml", "mass_180_5_spva.yaml", "variable_ppva_mujoco.yaml"},
        0.5);
    in.experiment = in.dir / "mass_134_ppva.yaml";
    const fs::path c = pneumarm::testing::FreshTempDir(OfThisTest("set_option_comparison"));
    std::ofstream(c / "rigs.yaml")
        << "base: " << kSource << "/config/sweeps/smoke_base.yaml\n"
        << "design: latin_hypercube\ncases: 3\nseed: 5\nparameters:\n"
        << "  - {path: robot.pneumatics.valve.dead_zone_fraction, range: [0.04, 0.06]}\n";
    std::ofstream(c / "small.yaml")
        << "rigs: rigs.yaml\ntrace_case: 1\ncontrollers: [{type: ppva}, {type: spva}]\n";
    in.comparison = c / "small.yaml";
    return in;
  }();
  return inputs;
}

// how the test runs a command of the table: its arguments before --set (DIR for its
// output folder, OUT for an output file), the input its record names, and the values
struct Invocation {
  std::string args;
  fs::path input;
  std::vector<std::string> values;  // valid values for its input
  std::string bad;                  // a value its reader refuses, and what it says
  std::string refusal;
};

// values of the experiment and its robot profile, the same for every command on one
const std::vector<std::string> kExperimentValues = {
    "seed=7", "robot.pneumatics.valve.dead_zone_fraction=0.06"};
const std::string kBadDeadZone = "robot.pneumatics.valve.dead_zone_fraction=0.9";
const std::string kDeadZoneRange = "pneumatics.valve.dead_zone_fraction: expected a number in [0, 0.5]";

Invocation InvocationOf(const std::string& command) {
  const Inputs& in = TheInputs();
  const std::string exp = in.experiment.string();
  const std::map<std::string, Invocation> invocations = {
      {"run", {"run " + exp + " --out DIR", in.experiment, kExperimentValues, kBadDeadZone,
               kDeadZoneRange}},
      {"render", {"render " + exp + " --frame 0.1 --size 64x48 --out OUT.png", in.experiment,
                  kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      {"deploy", {"deploy --experiment " + exp + " --unpaced --no-realtime --out DIR",
                  in.experiment, kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      {"emulate", {"emulate " + exp + " --no-realtime --listen 127.0.0.1:0 --exit-after 0.2",
                   in.experiment, kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      {"reproduce", {"reproduce --jobs 2 --experiments " + in.dir.string() + " --out DIR",
                     in.dir, kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      {"robustness", {"robustness --experiment " + exp + " --out DIR", in.experiment,
                      kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      {"calibrate", {"calibrate --experiments " + in.dir.string() + " --out OUT.yaml",
                     in.dir, kExperimentValues, kBadDeadZone, kDeadZoneRange}},
      // the sweep file's and the comparison file's own keys
      {"sweep", {"sweep " + kSource + "/config/sweeps/smoke.yaml --shard 1/8 --out DIR",
                 kSource + "/config/sweeps/smoke.yaml", {"name=records"}, "no_such=1",
                 "no_such: not a key of the schema"}},
      {"compare", {"compare " + in.comparison.string() + " --shard 1/3 --jobs 2 --out DIR",
                   in.comparison, {"name=records"}, "no_such=1",
                   "no_such: not a key of the schema"}},
  };
  const auto found = invocations.find(command);
  if (found == invocations.end()) {
    ADD_FAILURE() << command << ": a command of the --set table without an invocation here";
    return {};
  }
  return found->second;
}

// `args` with DIR and OUT replaced by places in `dir`
std::string Placed(std::string args, const fs::path& dir) {
  for (const auto& [name, place] : {std::pair<std::string, std::string>{"DIR", "out"},
                                    {"OUT", "out"}}) {
    const std::size_t at = args.find(name);
    if (at != std::string::npos) args.replace(at, name.size(), (dir / place).string());
  }
  return args;
}

std::string SetFlags(const std::vector<std::string>& values) {
  std::string flags;
  for (const std::string& v : values) flags += std::string(" ") + kSetFlag + " '" + v + "'";
  return flags;
}

class SetCommandTest : public ::testing::TestWithParam<SetCommand> {};

// a bad value: exit 2 before any work, the message naming --set, the key and its range,
// nothing written
TEST_P(SetCommandTest, ABadValueIsRefusedBeforeAnyWork) {
  const SetCommand& c = GetParam();
  const Invocation how = InvocationOf(c.command);
  if (how.args.empty()) return;
  const fs::path dir = pneumarm::testing::FreshTempDir(std::string("set_bad_") + c.command);
  const auto r = RunPneumarm(Placed(how.args, dir) + SetFlags({how.bad}));
  EXPECT_EQ(r.exit_code, 2) << r.out;
  EXPECT_NE(r.out.find(kSetFlag), std::string::npos) << r.out;
  EXPECT_NE(r.out.find(how.refusal), std::string::npos) << r.out;
  EXPECT_TRUE(fs::is_empty(dir)) << c.command << " wrote into " << dir;
}

// the commands of the table that write an output folder (the others say where their
// values are recorded instead: the table's test above)
std::vector<SetCommand> FolderCommands() {
  std::vector<SetCommand> with;
  for (const SetCommand& c : SetCommands()) {
    if (c.folder != nullptr) with.push_back(c);
  }
  return with;
}

class SetRecordTest : public ::testing::TestWithParam<SetCommand> {};

// a command with an output folder writes DIR/set.yaml, the one record's text for the
// values given (without --set none: run's own test)
TEST_P(SetRecordTest, AFolderHoldsTheRecordOfTheValues) {
  const SetCommand& c = GetParam();
  const Invocation how = InvocationOf(c.command);
  if (how.args.empty()) return;
  const fs::path dir = pneumarm::testing::FreshTempDir(std::string("set_record_") + c.command);
  const auto r = RunPneumarm(Placed(how.args, dir) + SetFlags(how.values) + " 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  const SetOption given{c.command, how.values};
  EXPECT_EQ(ReadText(dir / "out" / kSetRecordFile), SetRecordYaml(c.command, how.input,
                                                                   given.Values()));
  const YAML::Node back = YAML::LoadFile((dir / "out" / kSetRecordFile).string());
  EXPECT_EQ(back["set"].size(), how.values.size());
}

std::string CommandName(const ::testing::TestParamInfo<SetCommand>& info) {
  return info.param.command;
}

INSTANTIATE_TEST_SUITE_P(EveryCommand, SetCommandTest, ::testing::ValuesIn(SetCommands()),
                         CommandName);
INSTANTIATE_TEST_SUITE_P(EveryFolderCommand, SetRecordTest,
                         ::testing::ValuesIn(FolderCommands()), CommandName);

// robustness: a value reaches the loop it analyses (the loop delay it prints)
TEST(SetOption, RobustnessAnalysesTheLoopWithTheValues) {
  const fs::path dir = pneumarm::testing::FreshTempDir("set_robustness_delay");
  const auto r = RunPneumarm("robustness --experiment " + TheInputs().experiment.string() +
                             " --out " + (dir / "out").string() +
                             " --set robot.pneumatics.loop_delay.valve_command_s=0.004 2>&1");
  ASSERT_EQ(r.exit_code, 0) << r.out;
  EXPECT_NE(r.out.find("delay 4.00 ms"), std::string::npos) << r.out;
}

// a plugin controller's parameters, declared by its library, by the same path:
// controller.params.<name> on the command line is the file's params with that value
// (the same log, byte for byte), checked against the library's declaration; a sweep
// varies them and refuses a range beyond the declared one before any case
TEST(SetOption, APluginsParametersAreSetAndSweptAsItsLibraryDeclaresThem) {
  const fs::path dir = pneumarm::testing::FreshTempDir("set_plugin_params");
  const fs::path source = fs::path(kSource) / "config" / "experiments" / "mass_134_ppva.yaml";
  const std::string lib = PNEUMARM_EXAMPLE_PLUGIN;
  const fs::path plain = pneumarm::testing::WriteYamlWithValues(
      source, {{"duration_s", "0.5"}, {"controller.type", "plugin"}, {"controller.library", lib}},
      dir / "plugin.yaml");
  YAML::Node tree = YAML::LoadFile(plain.string());
  tree["controller"]["params"]["gain_scale"] = 2;
  const fs::path doubled = dir / "plugin_x2.yaml";
  std::ofstream(doubled) << YAML::Dump(tree) << "\n";
  const auto in_file = RunPneumarm("run " + doubled.string() + " --out " + (dir / "file").string());
  ASSERT_EQ(in_file.exit_code, 0) << in_file.out;
  const auto set = RunPneumarm("run " + plain.string() + " --out " + (dir / "set").string() +
                               " --set controller.params.gain_scale=2");
  ASSERT_EQ(set.exit_code, 0) << set.out;
  EXPECT_EQ(ReadText(dir / "set" / "log.csv"), ReadText(dir / "file" / "log.csv"));
  const auto nominal = RunPneumarm("run " + plain.string() + " --out " + (dir / "one").string());
  ASSERT_EQ(nominal.exit_code, 0) << nominal.out;
  EXPECT_NE(ReadText(dir / "one" / "log.csv"), ReadText(dir / "set" / "log.csv"));
  for (const auto& [value, says] :
       {std::pair<std::string, std::string>{"gain_scale=9",
                                            "controller.params.gain_scale: expected a number "
                                            "in [0.25, 4]"},
        {"no_such=1", "controller.params.no_such"}}) {
    const auto r = RunPneumarm("run " + plain.string() + " --out " + (dir / "bad").string() +
                               " --set controller.params." + value);
    EXPECT_EQ(r.exit_code, 2) << r.out;
    EXPECT_NE(r.out.find("--set: "), std::string::npos) << r.out;
    EXPECT_NE(r.out.find(says), std::string::npos) << r.out;
    EXPECT_FALSE(fs::exists(dir / "bad"));
  }
  // a sweep over the parameter: each case the run of its value
  std::ofstream(dir / "sweep.yaml") << "base: plugin.yaml\ndesign: grid\nparameters:\n"
                                    << "  - {path: controller.params.gain_scale, values: [1, 2]}\n";
  const auto sweep = RunPneumarm("sweep " + (dir / "sweep.yaml").string() + " --jobs 2 --out " +
                                 (dir / "sweep").string());
  ASSERT_EQ(sweep.exit_code, 0) << sweep.out;
  const std::string results = ReadText(dir / "sweep" / "results.csv");
  EXPECT_NE(results.find("controller.params.gain_scale"), std::string::npos) << results;
  EXPECT_NE(sweep.out.find("0 failed"), std::string::npos) << sweep.out;
  std::ofstream(dir / "wide.yaml") << "base: plugin.yaml\ndesign: latin_hypercube\ncases: 2\n"
                                   << "parameters:\n"
                                   << "  - {path: controller.params.gain_scale, range: [0.1, 2]}\n";
  const auto wide = RunPneumarm("sweep " + (dir / "wide.yaml").string() + " --out " +
                                (dir / "wide").string());
  EXPECT_EQ(wide.exit_code, 2) << wide.out;
  EXPECT_NE(wide.out.find("parameters[0]: " + (dir / "plugin.yaml").string() +
                          ": controller.params.gain_scale: expected a number in [0.25, 4]"),
            std::string::npos)
      << wide.out;
  EXPECT_FALSE(fs::exists(dir / "wide"));
}

}  // namespace
}  // namespace pneumarm::cli
