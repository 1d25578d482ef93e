#pragma once
// --set KEY=VALUE, declared once for every command that takes it: a key of the command's
// input set on the command line, by its path in the schema (docs/keys.md: `duration_s`,
// `controller.type`, `robot.pneumatics.valve.dead_zone_fraction`), its value read as YAML
// and checked by the one reader as the same key in the file would be
// (experiment::WithValues, the sweep's way of setting a case's values). The commands
// that take it are the table below (SetCommands), as output_options.hpp's table holds
// the outputs: AddSetOption registers --set only on a command the table has. A command
// given --set hands its output folder one record, DIR/set.yaml (the command, its input
// and the values), made only here (SetOption::Records) and written by the folder with
// the rest (config::FolderRecords), so that every folder says the same of the same
// values; a command whose output is no folder records them as the table says.

#include <CLI/CLI.hpp>

#include <filesystem>
#include <string>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"

namespace pneumarm::cli {

// what messages call the option, and the file it writes into an output folder
inline constexpr const char* kSetFlag = "--set";
inline constexpr const char* kSetRecordFile = "set.yaml";

// one command that takes --set
struct SetCommand {
  const char* command;  // as CommandPath names it ("run", "sweep")
  const char* what;     // whose keys it sets, for the help ("the experiment's")
  // the output folder option whose DIR gets set.yaml ("--out"); nullptr: the command
  // writes no folder, and `elsewhere` says where the values are recorded instead
  const char* folder;
  const char* elsewhere;
};

// the table: every command that takes --set
const std::vector<SetCommand>& SetCommands();

// the entry of `command`; throws std::logic_error if the table has none
const SetCommand& SetCommandOf(const std::string& command);

// --set as one command holds it: the values given, in order, and the command's name
struct SetOption {
  std::string command;             // CommandPath of the command it was registered on
  std::vector<std::string> given;  // each KEY=VALUE as given

  // the values: each KEY=VALUE split at its first '=', VALUE parsed as YAML (a scalar or
  // a flow list), origin "--set"; a key given twice is refused (InputError)
  experiment::KeyValues Values() const;
  // the output folder's record of the values: DIR/set.yaml saying the command, `input`
  // and the values; none without values
  config::FolderRecords Records(const std::filesystem::path& input) const;
};

// registers --set on `cmd` (repeatable, in the order given) into `set`, as the table
// declares it (std::logic_error for a command the table lacks). A value without '=' or
// whose VALUE is no YAML is refused while the flags are parsed (exit 2)
CLI::Option* AddSetOption(CLI::App* cmd, SetOption& set);

// DIR/set.yaml's text: the command, its input and the values as given
std::string SetRecordYaml(const std::string& command, const std::filesystem::path& input,
                          const experiment::KeyValues& set);

}  // namespace pneumarm::cli
