#pragma once
// PVA gain design by pole placement (paper section 4, eqs. 7-12).
//
// The closed loop of G(s) = b0 / (s^3 + a2 s^2 + a1 s) under u = kp e + kv de + ka dde
// has the characteristic polynomial (eq. 7)
//   s^3 + (b0 ka + a2) s^2 + (b0 kv + a1) s + b0 kp,
// matched term by term with the desired s^3 + a2d s^2 + a1d s + a0d (eq. 11).

#include <array>
#include <complex>
#include <string>

#include "pneumarm/control/plant_model.hpp"

namespace pneumarm::control {

// the design specification of the closed-loop dynamics (defaults: the paper's)
struct PoleSpec {
  double max_overshoot = 0.20;      // bound on the dominant pair's step overshoot [-]
  double settling_time_s = 1.4;     // 2 % settling time of the dominant pair [s]
  double third_pole_ratio = 10.0;   // third pole / dominant real part [-]
  // damping of the dominant pair [-]; 20 % overshoot needs at least 0.456, and the
  // paper rounds up to 0.5 (16.3 % overshoot), which gives its wn = 5.71 rad/s
  double damping_ratio = 0.5;
};

// the dominant second-order pair
struct DominantPair {
  double damping_ratio = 0.0;           // zeta [-]
  double natural_frequency_rad_s = 0.0;  // wn [rad/s]
};

// the three desired poles: the pair (upper one first) and the real third pole [1/s]
using Poles = std::array<std::complex<double>, 3>;

// the desired characteristic coefficients of eq. 11 (eqs. 8-10)
struct DesiredCoefficients {
  double a0d = 0.0;  // -P1 P2 P3 [1/s^3]
  double a1d = 0.0;  // P1 P2 + P2 P3 + P1 P3 [1/s^2]
  double a2d = 0.0;  // -(P1 + P2 + P3) [1/s] (the paper's eq. 10 calls it a3d)
};

// PVA gains of eq. 6
struct PvaGains {
  double kp = 0.0;  // position gain [V/m]
  double kv = 0.0;  // velocity gain [V s/m]
  double ka = 0.0;  // acceleration gain [V s^2/m]
};

// smallest damping whose step overshoot is at most `overshoot` (in (0, 1)):
// zeta = -ln(Mp) / sqrt(pi^2 + ln(Mp)^2)
double DampingRatioForOvershoot(double overshoot);
// step overshoot of a second-order pair: Mp = exp(-pi zeta / sqrt(1 - zeta^2))
double OvershootForDampingRatio(double damping_ratio);

// zeta from the spec and wn from the 2 % settling rule ts = 4 / (zeta wn);
// throws InputError if the spec is out of range or its damping ratio
// does not meet its overshoot bound
DominantPair DesignDominantPair(const PoleSpec& spec);
// -zeta wn +- i wn sqrt(1 - zeta^2) and -ratio zeta wn (underdamped pair, zeta < 1)
Poles DesiredPoles(const DominantPair& pair, double third_pole_ratio);
// eqs. 8-10; the imaginary parts cancel for a conjugate pair and are dropped
DesiredCoefficients CoefficientsFromPoles(const Poles& poles);

// the fastest a continuous design pole may be for a discrete loop of period T to follow
// it: |s| T <= pi/2, the pole at half the Nyquist frequency pi/T (beyond it the
// zero-order hold's phase lag of |s| T / 2 and the backward differences' error grow
// past a design on the continuous plant) [rad/s]
double FastestFollowedPole_rad_s(double period_s) noexcept;

// throws InputError "<law>: ..." when `fastest_pole_rad_s` (of the design `keys` name)
// is beyond FastestFollowedPole_rad_s(period_s), naming the pole, the limit and the keys
void RequireFollowedByTheLoop(const std::string& law, double fastest_pole_rad_s,
                              double period_s, const std::string& keys);
// DesiredCoefficients of the spec: DesignDominantPair, DesiredPoles, eqs. 8-10
DesiredCoefficients DesignCoefficients(const PoleSpec& spec);

// eq. 12: kp = a0d/b0, kv = (a1d - a1)/b0, ka = (a2d - a2)/b0
PvaGains GainsFromModel(const LinearModel& model, const DesiredCoefficients& desired) noexcept;

// the whole design at one equivalent mass: the spec's dominant pair and poles, eq. 5's
// model at `mass_kg` and eq. 12's gains on it
struct PvaDesign {
  DominantPair pair;
  Poles poles{};
  LinearModel model;
  PvaGains gains;
};

// DesignDominantPair, DesiredPoles, Eq5 at `mass_kg`, GainsFromModel; throws InputError
// for a bad spec or a mass outside [kMinDesignMass_kg, kMaxDesignMass_kg]
PvaDesign DesignAtMass(const PoleSpec& spec, const PlantModelParams& params, double mass_kg);

}  // namespace pneumarm::control
