// pneumarm keys: every key of the schema (robot profile, experiment) with its unit,
// range, default and source, as the Markdown table of docs/keys.md.

#include <iostream>

#include "commands.hpp"
#include "pneumarm/spec/key_table.hpp"

namespace pneumarm::cli {

void RegisterKeys(CLI::App& app, Runner& run) {
  CLI::App* cmd = app.add_subcommand(
      "keys",
      "Print every YAML key of a robot profile and an experiment with its unit, range (and "
      "why), default and source: the table of docs/keys.md");
  cmd->callback([&run] {
    run = [] {
      std::cout << spec::KeyTableMarkdown();
      return 0;
    };
  });
}

}  // namespace pneumarm::cli
