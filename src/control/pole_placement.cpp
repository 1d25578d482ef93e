#include "pneumarm/control/pole_placement.hpp"

#include <cmath>
#include <cstdio>
#include <stdexcept>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::control {
namespace {

constexpr double kPi = 3.14159265358979323846;
// 2 % settling: exp(-zeta wn ts) = 0.02 gives zeta wn ts = 3.91, rounded to 4 as usual
constexpr double kSettlingTimeConstants = 4.0;

void Require(bool ok, const std::string& what) {
  if (!ok) throw InputError("pole placement: " + what);
}

}  // namespace

double DampingRatioForOvershoot(double overshoot) {
  Require(overshoot > 0.0 && overshoot < 1.0,
          "overshoot must be in (0, 1), got " + std::to_string(overshoot));
  const double log_mp = std::log(overshoot);
  return -log_mp / std::sqrt(kPi * kPi + log_mp * log_mp);
}

double OvershootForDampingRatio(double damping_ratio) {
  Require(damping_ratio > 0.0 && damping_ratio < 1.0,
          "damping ratio must be in (0, 1), got " + std::to_string(damping_ratio));
  return std::exp(-kPi * damping_ratio / std::sqrt(1.0 - damping_ratio * damping_ratio));
}

double FastestFollowedPole_rad_s(double period_s) noexcept { return kPi / (2.0 * period_s); }

void RequireFollowedByTheLoop(const std::string& law, double fastest_pole_rad_s,
                              double period_s, const std::string& keys) {
  const double limit = FastestFollowedPole_rad_s(period_s);
  if (fastest_pole_rad_s <= limit) return;
  char text[320];
  std::snprintf(text, sizeof text,
                "the design's fastest pole, %.4g rad/s, is beyond what a loop of %.4g ms "
                "follows (|s| T <= pi/2: %.4g rad/s); change %s",
                fastest_pole_rad_s, 1e3 * period_s, limit, keys.c_str());
  throw InputError(law + ": " + text);
}

DominantPair DesignDominantPair(const PoleSpec& spec) {
  Require(spec.settling_time_s > 0.0,
          "settling_time_s must be > 0, got " + std::to_string(spec.settling_time_s));
  Require(spec.third_pole_ratio > 1.0,
          "third_pole_ratio must be > 1 (the pair must dominate), got " +
              std::to_string(spec.third_pole_ratio));
  const double zeta_min = DampingRatioForOvershoot(spec.max_overshoot);
  Require(spec.damping_ratio >= zeta_min && spec.damping_ratio < 1.0,
          "damping_ratio " + std::to_string(spec.damping_ratio) + " must be in [" +
              std::to_string(zeta_min) + ", 1) to keep the overshoot within " +
              std::to_string(spec.max_overshoot));
  DominantPair pair;
  pair.damping_ratio = spec.damping_ratio;
  pair.natural_frequency_rad_s =
      kSettlingTimeConstants / (spec.damping_ratio * spec.settling_time_s);
  return pair;
}

Poles DesiredPoles(const DominantPair& pair, double third_pole_ratio) {
  const double sigma = pair.damping_ratio * pair.natural_frequency_rad_s;
  const double omega_d = pair.natural_frequency_rad_s *
                         std::sqrt(1.0 - pair.damping_ratio * pair.damping_ratio);
  return {std::complex<double>(-sigma, omega_d), std::complex<double>(-sigma, -omega_d),
          std::complex<double>(-third_pole_ratio * sigma, 0.0)};
}

DesiredCoefficients CoefficientsFromPoles(const Poles& p) {
  DesiredCoefficients c;
  c.a0d = (-(p[0] * p[1] * p[2])).real();
  c.a1d = (p[0] * p[1] + p[1] * p[2] + p[0] * p[2]).real();
  c.a2d = (-(p[0] + p[1] + p[2])).real();
  return c;
}

DesiredCoefficients DesignCoefficients(const PoleSpec& spec) {
  return CoefficientsFromPoles(DesiredPoles(DesignDominantPair(spec), spec.third_pole_ratio));
}

PvaDesign DesignAtMass(const PoleSpec& spec, const PlantModelParams& params, double mass_kg) {
  if (!(mass_kg >= kMinDesignMass_kg && mass_kg <= kMaxDesignMass_kg)) {
    throw InputError("mass " + MessageNumber(mass_kg) + " kg: expected a number from " +
                     MessageNumber(kMinDesignMass_kg) + " to " + MessageNumber(kMaxDesignMass_kg) +
                     " kg");
  }
  PvaDesign d;
  d.pair = DesignDominantPair(spec);
  d.poles = DesiredPoles(d.pair, spec.third_pole_ratio);
  d.model = Eq5(params, mass_kg);
  d.gains = GainsFromModel(d.model, CoefficientsFromPoles(d.poles));
  return d;
}

PvaGains GainsFromModel(const LinearModel& model, const DesiredCoefficients& desired) noexcept {
  PvaGains g;
  g.kp = desired.a0d / model.b0;
  g.kv = (desired.a1d - model.a1) / model.b0;
  g.ka = (desired.a2d - model.a2) / model.b0;
  return g;
}

}  // namespace pneumarm::control
