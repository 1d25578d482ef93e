#include "set_option.hpp"

#include <yaml-cpp/yaml.h>

#include <stdexcept>

#include "output_options.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::cli {
namespace {

// KEY=VALUE split at the first '='; a message for a value that is none, else ""
std::string SplitProblem(const std::string& text, std::string* key, YAML::Node* value) {
  const std::size_t eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    return "expected KEY=VALUE (a key's path in docs/keys.md, e.g. duration_s=5), got '" + text +
           "'";
  }
  *key = text.substr(0, eq);
  try {
    *value = YAML::Load(text.substr(eq + 1));
    // a scalar without the parse's position: no line of a file to name
    if (value->IsScalar()) *value = YAML::Node(value->Scalar());
  } catch (const YAML::Exception& e) {
    return *key + ": the value is no YAML (" + e.msg + ")";
  }
  return "";
}

}  // namespace

const std::vector<SetCommand>& SetCommands() {
  static const std::vector<SetCommand> table = {
      {"run", "the experiment's", "--out", nullptr},
      {"render", "the experiment's", nullptr,
       "none: its output is one video or image file (--out), no folder to hold set.yaml; "
       "the values are those of the command line"},
      {"deploy", "the experiment's", "--out", nullptr},
      {"emulate", "the experiment's", nullptr,
       "none: it serves until stopped and writes no folder (--report and --timing are "
       "single files); the values are those of the command line"},
      {"reproduce", "every experiment's", "--out", nullptr},
      {"sweep", "the sweep file's (cases, seed, base, design, name)", "--out", nullptr},
      {"compare", "the comparison file's (cases, trace_case, rigs, name)", "--out", nullptr},
      {"robustness", "the experiment's", "--out", nullptr},
      {"calibrate", "both experiments' (and, as robot.<key>, the base profile's)", nullptr,
       "the written rig profile's command line (its header comment and the report's "
       "\"command\") holds each --set KEY=VALUE"},
  };
  return table;
}

const SetCommand& SetCommandOf(const std::string& command) {
  for (const SetCommand& c : SetCommands()) {
    if (c.command == command) return c;
  }
  throw std::logic_error(command + " --set: a command missing from the table of "
                         "src/cli/set_option.cpp");
}

CLI::Option* AddSetOption(CLI::App* cmd, SetOption& set) {
  set.command = CommandPath(cmd);
  const SetCommand& entry = SetCommandOf(set.command);
  return cmd
      ->add_option(kSetFlag, set.given,
                   std::string("Set one of ") + entry.what + " keys, by its path in docs/keys.md "
                   "(robot profile keys as robot.<key>), to a YAML value, checked as the file's "
                   "would be; repeatable, e.g. --set duration_s=5 --set "
                   "robot.pneumatics.valve.dead_zone_fraction=0.06")
      ->check(CLI::Validator(
          [](std::string& text) -> std::string {
            std::string key;
            YAML::Node value;
            return SplitProblem(text, &key, &value);
          },
          "KEY=VALUE"))
      ->allow_extra_args(false);
}

experiment::KeyValues SetOption::Values() const {
  experiment::KeyValues set{{}, kSetFlag};
  for (const std::string& text : given) {
    experiment::KeyValue kv;
    const std::string problem = SplitProblem(text, &kv.path, &kv.value);
    if (!problem.empty()) throw InputError(std::string(kSetFlag) + ": " + problem);
    for (const experiment::KeyValue& earlier : set.values) {
      if (earlier.path == kv.path) {
        throw InputError(std::string(kSetFlag) + ": " + kv.path + ": given twice");
      }
    }
    set.values.push_back(std::move(kv));
  }
  return set;
}

std::string SetRecordYaml(const std::string& command, const std::filesystem::path& input,
                          const experiment::KeyValues& set) {
  YAML::Emitter out;
  out.SetIndent(2);
  out << YAML::BeginMap;
  out << YAML::Key << "command" << YAML::Value << command;
  out << YAML::Key << "input" << YAML::Value << input.string();
  out << YAML::Key << "set" << YAML::Value << YAML::BeginMap;
  for (const experiment::KeyValue& kv : set.values) out << YAML::Key << kv.path << YAML::Value << kv.value;
  out << YAML::EndMap << YAML::EndMap;
  return "# pneumarm " + command + ": " + input.string() +
         " with these keys set on the command line (--set), each as the same key in the file\n" +
         out.c_str() + "\n";
}

config::FolderRecords SetOption::Records(const std::filesystem::path& input) const {
  const experiment::KeyValues set = Values();
  if (set.values.empty()) return {};
  return {{kSetRecordFile, SetRecordYaml(command, input, set)}};
}

}  // namespace pneumarm::cli
