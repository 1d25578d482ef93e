#pragma once
// The pneumarm subcommands. Each Register* adds one subcommand to the app and sets
// `run` to the function that carries it out once the flags are parsed; that
// function returns the process exit code.

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <map>
#include <string>
#include <utility>

#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::cli {

using Runner = std::function<int()>;

// the equivalent masses gains and linearize accept [kg] (control/plant_model.hpp)
inline constexpr double kMinMass_kg = control::kMinDesignMass_kg;
inline constexpr double kMaxMass_kg = control::kMaxDesignMass_kg;

// a flag's number: finite and within [lo, hi] `unit`; the help and the message state
// the limits as written (CLI11's own ranges print 309-digit bounds)
inline CLI::Validator Bounded(double lo, double hi, const std::string& unit) {
  char limits[96];
  std::snprintf(limits, sizeof limits, "%g to %g%s%s", lo, hi, unit.empty() ? "" : " ",
                unit.c_str());
  const std::string text = limits;
  return CLI::Validator(
      [lo, hi, text](std::string& value) -> std::string {
        double v = 0.0;
        if (!CLI::detail::lexical_cast(value, v) || !std::isfinite(v) || v < lo || v > hi) {
          return "expected a number from " + text + ", got '" + value + "'";
        }
        return "";
      },
      text);
}

// the flag (or argument) that sets each options field a library OptionError may name
using FlagNames = std::map<std::string, std::string>;

// `body`, with an OptionError about a field in `flags` rethrown as an InputError that
// names the flag instead of the field; any other error passes unchanged
inline Runner NamingFlags(FlagNames flags, Runner body) {
  return [flags = std::move(flags), body = std::move(body)] {
    try {
      return body();
    } catch (const OptionError& e) {
      const auto flag = flags.find(e.option());
      if (flag == flags.end()) throw;
      throw InputError(e.NamedAs(flag->second));
    }
  };
}

// the whole program on `app` (a default-constructed CLI::App): its description, the
// version flag, one subcommand required, and every subcommand below; tests build it
// to walk every option (tests/cli/commands_test.cpp)
void BuildApp(CLI::App& app, Runner& run);

void RegisterInertia(CLI::App& app, Runner& run);
void RegisterUrdf(CLI::App& app, Runner& run);
void RegisterRun(CLI::App& app, Runner& run);
void RegisterReproduce(CLI::App& app, Runner& run);
void RegisterGains(CLI::App& app, Runner& run);
void RegisterLinearize(CLI::App& app, Runner& run);
void RegisterEmulate(CLI::App& app, Runner& run);
void RegisterDeploy(CLI::App& app, Runner& run);
void RegisterRender(CLI::App& app, Runner& run);
void RegisterIdentify(CLI::App& app, Runner& run);
void RegisterSweep(CLI::App& app, Runner& run);
void RegisterCalibrate(CLI::App& app, Runner& run);
void RegisterRobustness(CLI::App& app, Runner& run);
void RegisterKeys(CLI::App& app, Runner& run);
void RegisterCompare(CLI::App& app, Runner& run);

}  // namespace pneumarm::cli
