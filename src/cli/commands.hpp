#pragma once
// The pneumarm subcommands. Each Register* adds one subcommand to the app and sets
// `run` to the function that carries it out once the flags are parsed; that
// function returns the process exit code.

#include <CLI/CLI.hpp>

#include <functional>

namespace pneumarm::cli {

using Runner = std::function<int()>;

void RegisterInertia(CLI::App& app, Runner& run);
void RegisterUrdf(CLI::App& app, Runner& run);
void RegisterRun(CLI::App& app, Runner& run);
void RegisterReproduce(CLI::App& app, Runner& run);
void RegisterGains(CLI::App& app, Runner& run);
void RegisterLinearize(CLI::App& app, Runner& run);
void RegisterEmulate(CLI::App& app, Runner& run);
void RegisterDeploy(CLI::App& app, Runner& run);
void RegisterRender(CLI::App& app, Runner& run);
void RegisterCalibrate(CLI::App& app, Runner& run);


}  // namespace pneumarm::cli
