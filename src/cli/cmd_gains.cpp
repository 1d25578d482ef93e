// pneumarm gains: the linear model (eq. 5) and the PVA gains (eq. 12) at one mass.

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>

#include "commands.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"

namespace pneumarm::cli {
namespace {

struct GainsOptions {
  double mass_kg = 0.0;
  bool json = false;
};

int RunGains(const GainsOptions& opt) {
  const control::PoleSpec spec;
  const control::PvaDesign design =
      control::DesignAtMass(spec, control::PlantModelParams{}, opt.mass_kg);
  const control::DominantPair& pair = design.pair;
  const control::Poles& poles = design.poles;
  const control::LinearModel& model = design.model;
  const control::PvaGains& gains = design.gains;

  if (opt.json) {
    nlohmann::ordered_json out;
    out["b0"] = model.b0;
    out["a1"] = model.a1;
    out["a2"] = model.a2;
    out["kp"] = gains.kp;
    out["kv"] = gains.kv;
    out["ka"] = gains.ka;
    out["poles"] = nlohmann::ordered_json::array();
    for (const auto& p : poles) out["poles"].push_back({p.real(), p.imag()});
    std::cout << out.dump(2) << "\n";
    return 0;
  }
  std::printf("PVA design at m_E = %.3f kg (Table 1 parameters)\n\n", opt.mass_kg);
  std::printf("linear model, eq. 5: G(s) = b0 / (s^3 + a2 s^2 + a1 s)\n");
  std::printf("  b0 = %12.5f  m/(V s^3)\n", model.b0);
  std::printf("  a1 = %12.5f  1/s^2\n", model.a1);
  std::printf("  a2 = %12.5f  1/s\n\n", model.a2);
  std::printf(
      "desired dynamics: zeta = %.3f, wn = %.3f rad/s (%.0f %% overshoot bound, "
      "%.2f s settling at 2 %%, third pole x%.0f)\n",
      pair.damping_ratio, pair.natural_frequency_rad_s, 100.0 * spec.max_overshoot,
      spec.settling_time_s, spec.third_pole_ratio);
  for (const auto& p : poles) std::printf("  pole %10.4f %+10.4f i  1/s\n", p.real(), p.imag());
  std::printf("\ngains, eq. 12:\n");
  std::printf("  kp = %12.5f  V/m\n", gains.kp);
  std::printf("  kv = %12.5f  V s/m\n", gains.kv);
  std::printf("  ka = %12.5f  V s^2/m\n", gains.ka);
  return 0;
}

}  // namespace

void RegisterGains(CLI::App& app, Runner& run) {
  auto opt = std::make_shared<GainsOptions>();
  CLI::App* cmd = app.add_subcommand(
      "gains",
      "Print the linear model (eq. 5) and the PVA gains (eq. 12) that place the paper's "
      "closed-loop poles at one equivalent mass");
  cmd->add_option("--mass", opt->mass_kg, "Equivalent mass m_E of joint 1 at the piston [kg]")
      ->required()
      ->check(Bounded(kMinMass_kg, kMaxMass_kg, "kg"));
  cmd->add_flag("--json", opt->json,
                "Print {b0, a1, a2, kp, kv, ka, poles: [[re, im], ...]} in SI units "
                "(b0 m/(V s^3), a1 1/s^2, a2 1/s, kp V/m, kv V s/m, ka V s^2/m, poles 1/s)");
  cmd->callback([opt, &run] { run = [opt] { return RunGains(*opt); }; });
}

}  // namespace pneumarm::cli
