#pragma once
// Pressure (and optionally temperature) dynamics of one cylinder chamber from the
// energy balance of an ideal gas (Richer & Hurmuzlu 2000, ASME J. Dyn. Sys. 122):
//
//   polytropic:  dp/dt = n R T_s q / V - n p (dV/dt) / V                 (T = T_s)
//   energy:      dp/dt = r R (sum q_i T_i) / V - r p (dV/dt) / V + (r - 1) Qw / V
//                dT/dt = R T / (p V c_v) (c_p sum q_i T_i - c_v q T - p dV/dt + Qw)
//                Qw    = h A_w (T_w - T)
// with q the net mass flow into the chamber and T_i the temperature of the gas of
// each flow (the supply's for inflow, the chamber's for outflow).

#include "pneumarm/pneumatics/valve.hpp"

namespace pneumarm::pneumatics {

// which energy balance the chambers follow
enum class ThermoModel {
  kPolytropic,  // chamber temperature fixed at T_s, exponent n (the paper's model)
  kEnergy,      // temperature states with wall heat transfer
};

// gas and thermodynamic constants
struct ThermoParams {
  ThermoModel model = ThermoModel::kPolytropic;
  // gas constant of air [J/(kg K)] (Table 1)
  double gas_constant_j_per_kg_k = 286.9;
  // heat capacity ratio c_p / c_v of the energy model [-] (Table 1 r)
  double heat_capacity_ratio = 1.4;
  // polytropic exponent n of the polytropic model [-] (Table 1 r: adiabatic)
  double polytropic_exponent = 1.4;
  // supply air temperature, also the exhaust side's and the initial one [K] (Table 1)
  double supply_temperature_k = 293.15;
  // cylinder wall temperature [K] (assumption: ambient, as the supply)
  double wall_temperature_k = 293.15;
  // wall heat transfer coefficient [W/(m^2 K)] (assumption: 30, natural-to-mild
  // forced convection, the range 10..50 reported by Carneiro & de Almeida 2006)
  double wall_heat_transfer_w_per_m2_k = 30.0;
  // chamber pressure at start and at the linearisation point [Pa] (Table 1 P0)
  double initial_pressure_pa = 3.85e5;
};

// derivatives of one chamber's state
struct ChamberRates {
  double pressure_pa_per_s = 0.0;
  double temperature_k_per_s = 0.0;  // zero in the polytropic model
};

// throws InputError for a non-positive constant or an exponent outside [1, 1.67]
void Validate(const ThermoParams& p);

// air mass p V / (R T) [kg]
double AirMass_kg(const ThermoParams& p, double pressure_pa, double temperature_k,
                  double volume_m3);

// wall heat flow into the gas [W] (energy model; zero for polytropic)
double WallHeatFlow_w(const ThermoParams& p, double temperature_k, double wall_area_m2);

// chamber derivatives for volume V [m^3] changing at dV/dt [m^3/s] with the port flow
ChamberRates ChamberDerivative(const ThermoParams& p, double pressure_pa, double temperature_k,
                               double volume_m3, double volume_rate_m3_per_s, double wall_area_m2,
                               const PortFlow& flow);

// advances one chamber over h [s]: linearly implicit Euler in the pressure (stable
// for the stiff fill of a small dead volume), air mass from the mass balance with the
// flow taken at the implicit point, temperature from p V = m R T at the end volume.
// Returns the mass flow [kg/s] that entered over the step (mass balance exact).
double AdvanceChamber(const ThermoParams& p, const PortFlow& flow, double volume_m3,
                      double volume_rate_m3_per_s, double end_volume_m3, double wall_area_m2,
                      double h_s, double* pressure_pa, double* temperature_k);

}  // namespace pneumarm::pneumatics
