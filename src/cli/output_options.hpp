#pragma once
// Every output option of every pneumarm subcommand, declared once: the flag, a folder
// or a file and of which kind (config::OutputOption). The command line registers each
// output flag from this table (AddOutputOption, which refuses a flag the table lacks),
// with the table's check on the value as CLI11 parses it, so that a refused output
// ends the parse with exit code 2 before any command starts; the commands check their
// outputs again through the same entries once their inputs are known (OutputOf).
// tests/cli/output_options_test.cpp tries every entry with a user's file, a user's
// folder, "", ".", a link and /dev/null, and fails for an output flag the table lacks.

#include <CLI/CLI.hpp>

#include <string>
#include <vector>

#include "pneumarm/config/output_target.hpp"

namespace pneumarm::cli {

// the table: every output option of every subcommand
const std::vector<config::OutputOption>& OutputOptions();

// the entry of `command`'s `flag` (command as in OutputOption::command, e.g. "sweep
// gather"); throws std::logic_error if the table has none
const config::OutputOption& OutputOf(const std::string& command, const std::string& flag);

// the command `cmd` is, as the table names it: its name after its parents' ("sweep
// gather"), without the program's
std::string CommandPath(const CLI::App* cmd);

// the table's check of `entry` as a CLI11 validator: config::CheckOutput without the
// inputs (which the command knows only later)
CLI::Validator OutputCheck(const config::OutputOption& entry);

// registers `flag` on `cmd` into `value` (a string or a path) as the table declares it,
// with OutputCheck on the value given, so that "" and a user's file or folder are
// refused while parsing; the option goes into the help group "Outputs". Throws
// std::logic_error for a flag the table lacks.
template <typename T>
CLI::Option* AddOutputOption(CLI::App* cmd, const std::string& flag, T& value,
                             const std::string& description) {
  return cmd->add_option(flag, value, description)
      ->check(OutputCheck(OutputOf(CommandPath(cmd), flag)))
      ->group("Outputs");
}

}  // namespace pneumarm::cli
