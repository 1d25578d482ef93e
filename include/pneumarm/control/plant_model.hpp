#pragma once
// The linear third-order model the controllers are designed on (paper eqs. 4-5):
//   G(s) = Y(s)/U(s) = b0 / (s (s^2 + a2 s + a1))
// with the denominator as corrected in DESIGN.md (a2 = C_f/m_E multiplies s^2,
// a1 = 4 r A^2 P0/(m_E V) multiplies s). This is the single copy of eq. 5.

namespace pneumarm::control {

// parameters of eq. 5, defaults from the paper's Table 1
struct PlantModelParams {
  double temperature_k = 293.15;            // T, average absolute temperature [K]
  double supply_pressure_pa = 3.85e5;       // P0, initial chamber pressure [Pa]
  double gas_constant_j_per_kg_k = 286.9;   // R, gas constant of air [J/(kg K)]
  double piston_area_m2 = 8.04e-4;          // A, piston cross-section [m^2]
  double heat_ratio = 1.4;                  // r, specific heat ratio [-]
  double flow_gain_kg_per_s_v = 6.7e-3;     // k_q, valve mass flow gain [kg/(s V)]
  double cylinder_volume_m3 = 3.62e-4;      // V, cylinder volume [m^3]
  double viscous_friction_n_s_per_m = 266.55;  // C_f, viscous friction [N s/m]
};

// coefficients of G(s) = b0 / (s^3 + a2 s^2 + a1 s)
struct LinearModel {
  double b0 = 0.0;  // input gain [m/(V s^3)]
  double a1 = 0.0;  // coefficient of s, pneumatic stiffness over mass [1/s^2]
  double a2 = 0.0;  // coefficient of s^2, viscous friction over mass [1/s]
};

// the equivalent masses a design at one mass (gains, linearize) accepts [kg]: 1 kg to
// 10 t, two decades around the paper's 86.5-180.5 kg either way (beyond, eq. 5's gains
// lose meaning)
inline constexpr double kMinDesignMass_kg = 1.0;
inline constexpr double kMaxDesignMass_kg = 10000.0;

// eq. 5 at equivalent mass `mass_kg` (> 0; not checked: callers in the control
// loop guard it, and the function stays noexcept and branch-free)
LinearModel Eq5(const PlantModelParams& params, double mass_kg) noexcept;

}  // namespace pneumarm::control
