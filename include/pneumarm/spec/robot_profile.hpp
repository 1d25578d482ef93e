#pragma once
// A robot profile (config/robot.yaml, config/robot_rig.yaml, a profile `calibrate` or
// `identify --robot-out` writes): the pneumatic actuator, the belt, the sensors and the
// controller's design model, as plain structs. Every key is declared once, below, with
// its unit, range and source; the reader, the writer and the key table visit these
// declarations. No MuJoCo: a profile is loaded without compiling any model.

#include <cstdint>
#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"
#include "pneumarm/spec/field.hpp"

namespace pneumarm::spec {

// the first joint's sensors: the magnetostrictive piston position sensor and the two
// chamber pressure transducers (sim/sensors.hpp models them); all are assumptions
struct SensorParams {
  double position_resolution_m = 5.0e-6;  // quantisation step [m], 0 for none
  double position_noise_std_m = 2.0e-6;   // noise standard deviation [m]
  double pressure_resolution_pa = 250.0;  // quantisation step [Pa], 0 for none
  double pressure_noise_std_pa = 500.0;   // noise standard deviation [Pa]
  std::uint64_t seed = 1;                 // noise stream, combined with the run's seed
};

enum class BeltModel {
  kRigid,     // the design model: joint 1 carries the arm directly (no belt joint)
  kFlexible,  // a spring-damper mode between the cylinder side and the arm (sim/belt.hpp)
};

// the timing belt from the cylinder's clamp to joint 1's pulley
struct BeltParams {
  BeltModel model = BeltModel::kRigid;
  // linear stiffness at the piston of the belt's two branches in parallel [N/m].
  // Assumption: a 25 mm polyurethane HTD 5M belt with steel cords, specific spring rate
  // c_spec = 632.5 kN (ELATECH catalogue), two branches of 0.55 m free span (the spans of
  // mjcf/cylindrical_arm.xml): 2 c_spec / 0.55 m
  double stiffness_n_per_m = 2.3e6;
  // linear damping at the piston [N s/m]. Assumption: a damping ratio of about 0.05 of
  // the mode at the 134 kg pose; polyurethane belts' loss factors are about 0.1
  double damping_n_s_per_m = 235.0;
};

// the eq. 5 values the PVA controllers are designed with, when a profile was
// identified from the rig (`identify --model piston --robot-out`); without them the
// design is the paper's, on Table 1
struct ControllerDesign {
  bool present = false;
  double flow_gain_kg_per_s_v = 6.7e-3;  // k_q of eq. 5 [kg/(s V)]
  double viscous_n_s_per_m = 266.55;     // C_f of eq. 5 [N s/m]
  double dead_zone_estimate_v = 0.25;    // the driver's dead-zone inverse [V]
};

struct RobotProfile {
  pneumatics::ActuatorParams pneumatics;
  BeltParams belt;
  SensorParams sensors;
  ControllerDesign controller_design;
};

// ---- the declarations -------------------------------------------------------------

template <class V>
void Visit(V& v, pneumatics::CylinderParams& p) {
  v.Number({"area_m2", "m^2", 1e-5, 0.1,
            "bores of 3.6 to 360 mm: beyond the pneumatic cylinders on the market (6-320 mm)",
            "piston cross-section (Table 1, 32 mm bore)", Origin::kPaper},
           p.area_m2);
  v.Number({"swept_volume_m3", "m^3", 1e-7, 0.1,
            "an order of magnitude beyond any cylinder of this kind either way",
            "area times stroke (Table 1; stroke = V / A = 0.450 m)", Origin::kPaper},
           p.swept_volume_m3);
  v.Number({"dead_volume_a_m3", "m^3", 1e-8, 1e-2,
            "10 mm^3 (a port's bore) to 10 l (a reservoir on the line)",
            "chamber A's volume at y = 0 with port and hose (end cap plus ~0.2 m of 8 mm hose, "
            "4 % of V)",
            Origin::kAssumption},
           p.dead_volume_a_m3);
  v.Number({"dead_volume_b_m3", "m^3", 1e-8, 1e-2,
            "10 mm^3 (a port's bore) to 10 l (a reservoir on the line)",
            "chamber B's volume at y = stroke (as chamber A)", Origin::kAssumption},
           p.dead_volume_b_m3);
}

template <class V>
void Visit(V& v, pneumatics::ValveParams& p) {
  using pneumatics::ValveFlowModel;
  Choice(v,
         {"flow_model", "", 0, 0, "", "iso6358 (nonlinear orifices) | linear (k_q, as eq. 5)",
          Origin::kSetting},
         p.flow_model, {{"iso6358", ValveFlowModel::kIso6358}, {"linear", ValveFlowModel::kLinear}});
  v.Number({"max_command_v", "V", 0.1, 24.0,
            "valve command ranges are 0-10 V or +-10 V; 24 V is the supply of the driver",
            "command for full spool stroke (paper 5.1: -5 to +5 V)", Origin::kPaper},
           p.max_command_v);
  v.Number({"dead_zone_fraction", "-", 0.0, 0.5,
            "an overlap beyond half the spool's half stroke leaves no metering range",
            "overlap toward the P->A edges, fraction of the half stroke (paper 5.3: about 5 %)",
            Origin::kPaper},
           p.dead_zone_fraction);
  v.Number({"dead_zone_negative_fraction", "-", 0.0, 0.5,
            "an overlap beyond half the spool's half stroke leaves no metering range",
            "overlap toward the P->B edges; absent: as dead_zone_fraction (a symmetric valve)",
            Origin::kAssumption},
           p.dead_zone_negative_fraction, {&p.dead_zone_fraction, &p.dead_zone_negative_given});
  v.Number({"null_offset_v", "V", -1.0, 1.0,
            "a valve's electrical zero drifts by some 10 mV; 1 V is a fifth of the stroke",
            "the command at which the spool sits centred (0: an ideal valve)", Origin::kAssumption},
           p.null_offset_v);
  v.Number({"spool_max_rate_per_s", "1/s", 0.0, 1e4,
            "1e4 half strokes per second is a 0.1 ms stroke, 30 times faster than any "
            "proportional spool",
            "spool slew-rate limit in half strokes per second (0: none)", Origin::kAssumption},
           p.spool_max_rate_per_s);
  v.Number({"hysteresis_fraction", "-", 0.0, 0.2,
            "datasheets give below 1 % to a few %; 20 % is an order of magnitude beyond",
            "full width of the play between command and spool, fraction of the half stroke "
            "(0: none)",
            Origin::kAssumption},
           p.hysteresis_fraction);
  v.Integer({"spool_order", "", 1, 2, "the spool model is first or second order",
             "order of the spool dynamics (1st order is enough below 100 Hz)", Origin::kAssumption},
            p.spool_order);
  v.Number({"spool_bandwidth_hz", "Hz", 1.0, 2000.0,
            "proportional spools reach 20-300 Hz; 2 kHz is beyond servo valves",
            "spool -3 dB bandwidth (Festo MPYE class: 65-125 Hz by size)", Origin::kAssumption},
           p.spool_bandwidth_hz);
  v.Number({"spool_damping_ratio", "-", 0.05, 5.0,
            "a spool ringing below 0.05 or creeping beyond 5 is no valve of this class",
            "damping ratio of the 2nd-order spool", Origin::kAssumption},
           p.spool_damping_ratio);
  v.UsedWhen(p.spool_order == 2, "pneumatics.valve.spool_order is 2");
  v.Number({"sonic_conductance_m3_per_s_pa", "m^3/(s Pa)", 1e-11, 1e-5,
            "0.001 to 1000 l/(s bar): an order of magnitude beyond the valves that feed "
            "cylinders of 6-320 mm",
            "one fully open metering edge (5.9 l/(s bar): Table 1's k_q just outside the dead "
            "zone at P0)",
            Origin::kAssumption},
           p.sonic_conductance_m3_per_s_pa);
  v.Number({"exhaust_edge_ratio", "-", 0.5, 2.0,
            "edges ground to one drawing differ by some 10 % (the reference rig's prior: "
            "0.85-1.2); a factor of 2 either way is another port size",
            "conductance of the exhaust edges (A->T, B->T) over the supply edges' (P->A, P->B), "
            "both flow laws; the leaks keep their own (1: equal edges)",
            Origin::kAssumption},
           p.exhaust_edge_ratio);
  v.Number({"opening_ratio_1pct", "-", 0.0, 3.0,
            "0: no opening yet; 3 x the ideal port's opening is a port shaped to open faster "
            "than any notch of this class",
            "opening 1 % of the half stroke past the overlap over the ideal linear opening "
            "there (1: ideal; the openings must rise with the travel)",
            Origin::kAssumption},
           p.opening_ratio_1pct);
  v.Number({"opening_ratio_2pct", "-", 0.0, 3.0, "as opening_ratio_1pct",
            "the same at 2 % of the half stroke past the overlap", Origin::kAssumption},
           p.opening_ratio_2pct);
  v.Number({"opening_ratio_4pct", "-", 0.0, 3.0, "as opening_ratio_1pct",
            "the same at 4 % past the overlap; beyond it linear to full opening",
            Origin::kAssumption},
           p.opening_ratio_4pct);
  v.Number({"critical_pressure_ratio", "-", 0.01, 0.9,
            "ISO 6358's b lies between 0 and the nozzle's 0.528; spool valves 0.2-0.5",
            "ISO 6358 critical pressure ratio b (typical of spool valves)", Origin::kAssumption},
           p.iso.critical_ratio);
  v.Number({"laminar_pressure_ratio", "-", 0.5, 0.9999,
            "the laminar end lies just below 1 (ISO 6358-1:2013: 0.999)",
            "ISO 6358 pressure ratio where the flow turns laminar", Origin::kAssumption},
           p.iso.laminar_ratio);
  v.Number({"subsonic_index", "-", 0.3, 1.0,
            "ISO 6358-1:2013 leaves m to measurement (0.5, a sharp orifice's ellipse, where "
            "none is made); 0.3-1 brackets a valve's index about 0.5 several times over",
            "ISO 6358-1:2013 subsonic index m: psi = (1 - ((s - b) / (1 - b))^2)^m (0.5: the "
            "1989 ellipse)",
            Origin::kAssumption},
           p.iso.subsonic_index);
  v.Number({"leak_conductance_supply_m3_per_s_pa", "m^3/(s Pa)", 0.0, 1e-8,
            "a leak of a fully open 1 l/(s bar) edge is no closed valve",
            "leak of each closed supply edge (0.5 % of full opening)", Origin::kAssumption},
           p.leak_conductance_supply_m3_per_s_pa);
  v.Number({"leak_conductance_exhaust_m3_per_s_pa", "m^3/(s Pa)", 0.0, 1e-8,
            "a leak of a fully open 1 l/(s bar) edge is no closed valve",
            "leak of each exhaust edge (1.36 x the supply leak centres the equilibrium at P0)",
            Origin::kAssumption},
           p.leak_conductance_exhaust_m3_per_s_pa);
  v.Number({"flow_gain_kg_per_s_v", "kg/(s V)", 1e-5, 1.0,
            "an order of magnitude beyond the valves of cylinders of this kind either way",
            "linear flow law's gain (Table 1 k_q)", Origin::kPaper},
           p.flow_gain_kg_per_s_v);
  v.Number({"linear_limit_band_fraction", "-", 1e-4, 0.5,
            "a fraction of the pressure span",
            "linear flow law: the flow fades over this fraction of (supply - exhaust) next to "
            "either limit",
            Origin::kAssumption},
           p.linear_limit_band_fraction);
  v.UsedWhen(p.flow_model == ValveFlowModel::kLinear, "pneumatics.valve.flow_model is linear");
  v.Number({"supply_pressure_pa", "Pa", 1.2e5, 2.0e6,
            "absolute; shop air is 4-10 bar, pneumatic components are rated to 10-16 bar",
            "supply pressure, absolute (6 bar shop air)", Origin::kAssumption},
           p.supply_pressure_pa);
  v.Number({"exhaust_pressure_pa", "Pa", 5.0e4, 2.0e5,
            "absolute; the atmosphere at 5500 m to a back-pressured silencer",
            "exhaust pressure, absolute (the standard atmosphere)", Origin::kAssumption},
           p.exhaust_pressure_pa);
}

template <class V>
void Visit(V& v, pneumatics::ThermoParams& p) {
  using pneumatics::ThermoModel;
  Choice(v,
         {"model", "", 0, 0, "",
          "polytropic (the paper's, T fixed) | energy (temperature states, wall heat transfer)",
          Origin::kSetting},
         p.model, {{"polytropic", ThermoModel::kPolytropic}, {"energy", ThermoModel::kEnergy}});
  v.Number({"gas_constant_j_per_kg_k", "J/(kg K)", 250.0, 350.0,
            "the gases a pneumatic rig runs on: air 287, nitrogen 297",
            "specific gas constant (Table 1)", Origin::kPaper},
           p.gas_constant_j_per_kg_k);
  v.Number({"heat_capacity_ratio", "-", 1.0, 1.67,
            "between an isothermal process and a monatomic gas",
            "ratio of specific heats r (Table 1; energy model)", Origin::kPaper},
           p.heat_capacity_ratio);
  v.UsedWhen(p.model == ThermoModel::kEnergy, "pneumatics.thermodynamics.model is energy");
  v.Number({"polytropic_exponent", "-", 1.0, 1.67,
            "between isothermal (1) and a monatomic gas's adiabat",
            "polytropic exponent (Table 1 r: adiabatic)", Origin::kPaper},
           p.polytropic_exponent);
  v.UsedWhen(p.model == ThermoModel::kPolytropic,
             "pneumatics.thermodynamics.model is polytropic");
  v.Number({"supply_temperature_k", "K", 230.0, 370.0,
            "-40 to +100 C, the operating range of pneumatic components",
            "supply air temperature (Table 1 T)", Origin::kPaper},
           p.supply_temperature_k);
  v.Number({"wall_temperature_k", "K", 230.0, 370.0,
            "-40 to +100 C, the operating range of pneumatic components",
            "cylinder wall temperature (ambient)", Origin::kAssumption},
           p.wall_temperature_k);
  v.UsedWhen(p.model == ThermoModel::kEnergy, "pneumatics.thermodynamics.model is energy");
  v.Number({"wall_heat_transfer_w_per_m2_k", "W/(m^2 K)", 0.0, 1000.0,
            "the literature's 10-50 for cylinder chambers; 1000 is forced convection in water",
            "wall heat transfer coefficient (energy model; 10-50 in the literature)",
            Origin::kAssumption},
           p.wall_heat_transfer_w_per_m2_k);
  v.UsedWhen(p.model == ThermoModel::kEnergy, "pneumatics.thermodynamics.model is energy");
  v.Number({"initial_pressure_pa", "Pa", 5.0e4, 2.0e6,
            "absolute; between the exhaust and the supply of any rig of this kind",
            "both chambers' pressure at the start (Table 1 P0)", Origin::kPaper},
           p.initial_pressure_pa);
}

template <class V>
void Visit(V& v, pneumatics::FrictionParams& p) {
  using pneumatics::FrictionModel;
  Choice(v, {"model", "", 0, 0, "", "viscous | lugre | stribeck", Origin::kSetting}, p.model,
         {{"viscous", FrictionModel::kViscous},
          {"lugre", FrictionModel::kLuGre},
          {"stribeck", FrictionModel::kStribeck}});
  v.Number({"viscous_n_s_per_m", "N s/m", 0.0, 1e5,
            "an order of magnitude beyond the viscous friction of cylinders of 6-320 mm",
            "viscous friction C_f (Table 1)", Origin::kPaper},
           p.viscous_n_s_per_m);
  v.Number({"coulomb_n", "N", 0.0, 1e4,
            "10 kN is beyond the seals' share (a few %) of the largest cylinders' force",
            "Coulomb friction F_c (32 mm rodless cylinder: ~3 % of A x 1 bar)", Origin::kAssumption},
           p.coulomb_n);
  v.UsedWhen(p.model != FrictionModel::kViscous,
             "pneumatics.friction.model is lugre or stribeck");
  v.Number({"static_n", "N", 0.0, 1e4,
            "beyond the breakaway force of any cylinder of this kind",
            "static (breakaway) friction F_s, at least F_c (1.6 x Coulomb)", Origin::kAssumption},
           p.static_n);
  v.UsedWhen(p.model != FrictionModel::kViscous,
             "pneumatics.friction.model is lugre or stribeck");
  v.Number({"stribeck_velocity_m_per_s", "m/s", 1e-5, 1.0,
            "the Stribeck dip lies at mm/s to cm/s for lip seals",
            "Stribeck velocity", Origin::kAssumption},
           p.stribeck_velocity_m_per_s);
  v.UsedWhen(p.model != FrictionModel::kViscous,
             "pneumatics.friction.model is lugre or stribeck");
  v.Number({"stribeck_exponent", "-", pneumatics::kMinStribeckExponent,
            pneumatics::kMaxStribeckExponent,
            "the lower end drops to F_c just above rest, the upper holds F_s nearly to v_s: "
            "beyond the 0.5-2 the literature fits (Armstrong-Helouvry et al. 1994, Olsson et "
            "al. 1998)",
            "the Stribeck curve's shape delta in exp(-|v / v_s|^delta): 2 the Gaussian "
            "(the model's curve before the key), 1 the exponential",
            Origin::kAssumption},
           p.stribeck_exponent);
  v.UsedWhen(p.model != FrictionModel::kViscous,
             "pneumatics.friction.model is lugre or stribeck");
  v.Number({"bristle_stiffness_n_per_m", "N/m", 1e3, 1e9,
            "presliding of 1 mm to 10 nm at 10 N: beyond seals either way",
            "LuGre bristle stiffness sigma0 (40 um presliding at F_s)", Origin::kAssumption},
           p.bristle_stiffness_n_per_m);
  v.UsedWhen(p.model == FrictionModel::kLuGre, "pneumatics.friction.model is lugre");
  v.Number({"bristle_damping_n_s_per_m", "N s/m", 0.0, 1e6,
            "beyond critical damping of the stuck piston at the stiffest bristle",
            "LuGre bristle damping sigma1 (the stuck piston at zeta ~ 0.15)", Origin::kAssumption},
           p.bristle_damping_n_s_per_m);
  v.UsedWhen(p.model == FrictionModel::kLuGre, "pneumatics.friction.model is lugre");
  v.Number({"bristle_damping_velocity_m_per_s", "m/s", 0.0, 1.0,
            "0 keeps sigma1 at every velocity; beyond 1 m/s the damping fades nowhere "
            "within a cylinder's speeds",
            "the velocity v_d over which the LuGre bristle damping fades, sigma1(v) = sigma1 "
            "exp(-(v / v_d)^2) (Canudas de Wit et al. 1995: the presliding and the stuck "
            "piston damped, the sliding piston not); 0: constant sigma1 (the shipped law)",
            Origin::kAssumption},
           p.bristle_damping_velocity_m_per_s);
  v.UsedWhen(p.model == FrictionModel::kLuGre, "pneumatics.friction.model is lugre");
  v.Number({"smoothing_velocity_m_per_s", "m/s", 1e-6, 0.1,
            "a tanh width beyond 0.1 m/s is no dry friction",
            "tanh width of the Stribeck map", Origin::kAssumption},
           p.smoothing_velocity_m_per_s);
  v.UsedWhen(p.model == FrictionModel::kStribeck, "pneumatics.friction.model is stribeck");
  v.Number({"pressure_coefficient_n_per_pa", "N/Pa", 0.0, 1e-3,
            "1e-3 N/Pa is 100 N per bar, beyond lip seals of this size",
            "rise of F_c and F_s per Pa of summed chamber gauge pressure (0: none; Belforte et "
            "al. 2003: about linear)",
            Origin::kAssumption},
           p.pressure_coefficient_n_per_pa);
  v.UsedWhen(p.model != FrictionModel::kViscous,
             "pneumatics.friction.model is lugre or stribeck");
}

template <class V>
void Visit(V& v, pneumatics::SupplyParams& p) {
  using pneumatics::SupplyModel;
  Choice(v,
         {"model", "", 0, 0, "", "ideal (constant supply pressure) | line (a volume behind a "
                                 "regulator)",
          Origin::kSetting},
         p.model, {{"ideal", SupplyModel::kIdeal}, {"line", SupplyModel::kLine}});
  v.Number({"volume_m3", "m^3", 1e-6, 1.0,
            "1 cm^3 to a 1 m^3 receiver",
            "line: hose and base profiles (~3 m of 8 mm hose)", Origin::kAssumption},
           p.volume_m3);
  v.UsedWhen(p.model == SupplyModel::kLine, "pneumatics.supply.model is line");
  v.Number({"regulator_conductance_m3_per_s_pa", "m^3/(s Pa)", 1e-10, 1e-5,
            "0.01 to 1000 l/(s bar)",
            "line: the regulator's sonic conductance (1/8\" regulator, ~1000 Nl/min)",
            Origin::kAssumption},
           p.regulator_conductance_m3_per_s_pa);
  v.UsedWhen(p.model == SupplyModel::kLine, "pneumatics.supply.model is line");
}

template <class V>
void Visit(V& v, pneumatics::ActuatorParams& p) {
  v.Integer({"substeps", "", 1, 1000, "sub-steps per physics step",
             "sub-steps of the stiff pneumatic states per physics step (docs/pneumatics.md, "
             "\"Choosing the timestep\")",
             Origin::kSetting},
            p.substeps);
  v.Section({"cylinder", "rodless double-acting cylinder of joint 1", false, true},
            [&](auto& s) { Visit(s, p.cylinder); });
  v.Section({"valve", "5/3 proportional valve", false, true},
            [&](auto& s) { Visit(s, p.valve); });
  v.Section({"thermodynamics", "the chambers' gas", false, true},
            [&](auto& s) { Visit(s, p.thermo); });
  v.Section({"friction", "the piston's seals", false, true},
            [&](auto& s) { Visit(s, p.friction); });
  v.Section({"supply", "what feeds the valve's P port", false, true},
            [&](auto& s) { Visit(s, p.supply); });
  v.Section({"loop_delay", "the rig's loop delay", false, true}, [&](auto& s) {
    s.Number({"valve_command_s", "s", 0.0, 0.1,
              "100 ms is 55 control periods, beyond any rig's loop",
              "transport delay of the valve command: A/D, computation, D/A and the sensor's "
              "latency (0: the design model)",
              Origin::kAssumption},
             p.loop_delay_s);
    s.Number({"sensor_s", "s", 0.0, 0.1,
              "100 ms is 55 control periods, beyond any rig's loop",
              "transport delay of the sensors: the controller sees the piston position and "
              "the chamber pressures this long late (their conversion and bus; 0: the "
              "design model). A log shows only the sum with valve_command_s",
              Origin::kAssumption},
             p.sensor_delay_s);
  });
}

template <class V>
void Visit(V& v, BeltParams& p) {
  Choice(v,
         {"model", "", 0, 0, "",
          "rigid (the design model) | flexible (a spring-damper mode, sim/belt.hpp)",
          Origin::kSetting},
         p.model, {{"rigid", BeltModel::kRigid}, {"flexible", BeltModel::kFlexible}});
  v.Number({"stiffness_n_per_m", "N/m", 1e3, 1e9,
            "a mode of 3 Hz to 3 kHz at the arm's masses",
            "flexible: the two branches' stiffness at the piston (HTD 5M, 2 c_spec / 0.55 m)",
            Origin::kAssumption},
           p.stiffness_n_per_m);
  v.UsedWhen(p.model == BeltModel::kFlexible, "belt.model is flexible");
  v.Number({"damping_n_s_per_m", "N s/m", 0.0, 1e5,
            "beyond critical damping of the stiffest mode",
            "flexible: the belt's damping at the piston (damping ratio ~0.05 at 134 kg)",
            Origin::kAssumption},
           p.damping_n_s_per_m);
  v.UsedWhen(p.model == BeltModel::kFlexible, "belt.model is flexible");
}

template <class V>
void Visit(V& v, SensorParams& p) {
  v.Number({"position_resolution_m", "m", 0.0, 1e-3, "a millimetre step is no servo sensor",
            "position quantisation step (magnetostrictive sensor on RS-485, 5 um; 0: none)",
            Origin::kAssumption},
           p.position_resolution_m);
  v.Number({"position_noise_std_m", "m", 0.0, 1e-3, "a millimetre of noise is no servo sensor",
            "position noise standard deviation", Origin::kAssumption},
           p.position_noise_std_m);
  v.Number({"pressure_resolution_pa", "Pa", 0.0, 1e4,
            "0.1 bar steps: an 8-bit A/D over 0-25 bar",
            "pressure quantisation step (12-bit A/D over 0-10 bar; 0: none)", Origin::kAssumption},
           p.pressure_resolution_pa);
  v.Number({"pressure_noise_std_pa", "Pa", 0.0, 1e4, "0.1 bar of noise, 1 % of 10 bar",
            "pressure noise standard deviation (0.05 % of 10 bar)", Origin::kAssumption},
           p.pressure_noise_std_pa);
  v.Seed({"seed", "", 0, 2147483647, "a non-negative 31-bit integer",
          "noise stream, combined with each run's seed", Origin::kSetting},
         p.seed);
}

template <class V>
void Visit(V& v, ControllerDesign& p) {
  v.Number({"flow_gain_kg_per_s_v", "kg/(s V)", 1e-5, 1.0,
            "an order of magnitude beyond the valves of cylinders of this kind either way",
            "eq. 5's k_q (the identified valve's gain just outside the dead zone at P0)",
            Origin::kSetting},
           p.flow_gain_kg_per_s_v);
  v.Number({"viscous_n_s_per_m", "N s/m", 0.0, 1e5,
            "an order of magnitude beyond the viscous friction of cylinders of 6-320 mm",
            "eq. 5's C_f", Origin::kSetting},
           p.viscous_n_s_per_m);
  v.Number({"dead_zone_estimate_v", "V", 0.0, 2.5, "at most half the valve's 5 V range",
            "the driver's dead-zone inverse (the two sides' mean)", Origin::kSetting},
           p.dead_zone_estimate_v);
}

template <class V>
void Visit(V& v, RobotProfile& p) {
  v.Section({"pneumatics", "the pneumatic actuator of joint 1", true, true},
            [&](auto& s) { Visit(s, p.pneumatics); });
  v.Section({"belt", "the timing belt from the cylinder's clamp to joint 1's pulley", false, true},
            [&](auto& s) { Visit(s, p.belt); });
  v.Section({"sensors", "the piston position and chamber pressure sensors", true, false},
            [&](auto& s) { Visit(s, p.sensors); });
  v.OptionalSection({"controller_design",
                     "the PVA's design model when the profile was identified from a rig "
                     "(absent: Table 1)",
                     false, false},
                    p.controller_design.present,
                    [&](auto& s) { Visit(s, p.controller_design); });
}

// ---- reading, checking, writing ------------------------------------------------------

// checks across keys (supply above exhaust, F_s >= F_c, ...); throws InputError naming
// `origin` and the first bad key
void Validate(const RobotProfile& p, const std::string& origin);

// reads a profile file: every key checked against its declaration, unknown keys and
// missing required sections refused, then Validate; InputError names file, line and key
RobotProfile ReadRobotProfile(const std::filesystem::path& file);
// the same from a parsed top-level mapping (its origin names it in messages)
RobotProfile ReadRobotProfile(config::YamlSection& root);

// the profile as YAML: every key at full precision (RoundTripNumber), each with its unit
// and source as a comment, `header` (lines without '#') as the file's opening comment.
// Reading the text back gives `p` exactly; writing that again gives the same bytes. A
// profile the reader would refuse (a key out of its range) is an InputError, not a file.
// `notes` replace the kind in the comments of the keys they name (a fit's unknowns)
std::string WriteRobotProfile(const RobotProfile& p, const std::vector<std::string>& header,
                              const std::map<std::string, std::string>& notes = {});

// eq. 5's parameters (control/plant_model.hpp) of an actuator: Table 1's T, P0, R, A,
// r (the polytropic exponent, or the heat capacity ratio with temperature states),
// k_q, V and C_f as the actuator has them
control::PlantModelParams Eq5Params(const pneumatics::ActuatorParams& p);

// the design model of the PVA controllers on `p`: eq. 5 of its actuator, with the
// controller_design's k_q and C_f when the profile has that section
control::PlantModelParams DesignModel(const RobotProfile& p);

}  // namespace pneumarm::spec
