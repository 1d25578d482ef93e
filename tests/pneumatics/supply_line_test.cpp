#include "pneumarm/pneumatics/supply_line.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>

#include "pneumarm/input_error.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"

namespace pneumarm::pneumatics {
namespace {

constexpr double kDt = 4.5e-4;  // s, the pneumatic sub-step of the Table 3 runs (1.8 ms / 4)
constexpr double kMid = 0.225;  // m, mid-stroke

ActuatorParams WithLine() {
  ActuatorParams p;
  p.supply.model = SupplyModel::kLine;
  return p;
}

TEST(SupplyLine, LineAirChangesByTheRegulatorsInflowLessTheValvesDraw) {
  ActuatorParams p = WithLine();
  p.thermo.model = ThermoModel::kEnergy;
  ActuatorState s = InitialState(p);
  EXPECT_EQ(s.supply_pressure_pa, p.valve.supply_pressure_pa);
  double y = 0.3;
  const double m0 = LineAirMass_kg(p.supply, p.thermo, s.supply_pressure_pa);
  double net_in = 0.0;
  double drawn = 0.0;
  double lowest = s.supply_pressure_pa;
  for (int i = 0; i < 4000; ++i) {
    const double u = 4.0 * std::sin(i * 0.004);
    const double v = -0.15 * std::cos(i * 0.003);
    const StepResult r = Advance(p, s, u, y, v, kDt);
    net_in += (r.mean_regulator_flow_kg_per_s - r.mean_supply_draw_kg_per_s) * kDt;
    drawn += r.mean_supply_draw_kg_per_s * kDt;
    s = r.state;
    y += v * kDt;
    lowest = std::min(lowest, s.supply_pressure_pa);
  }
  const double m1 = LineAirMass_kg(p.supply, p.thermo, s.supply_pressure_pa);
  // the valve drew more than the line holds, and the line sagged
  EXPECT_GT(drawn, m0);
  EXPECT_LT(lowest, 0.9 * p.valve.supply_pressure_pa);
  EXPECT_NEAR(m1 - m0, net_in, 1e-11 * m0);
}

TEST(SupplyLine, WhatLeavesTheLineIsWhatTheChambersReceive) {
  // only the supply edges pass air: the valve centred, its supply leak raised, no
  // exhaust leak; isothermal chambers, so their air is p V / (R T) exactly
  ActuatorParams p = WithLine();
  p.thermo.polytropic_exponent = 1.0;
  p.valve.leak_conductance_supply_m3_per_s_pa = 1.0e-8;
  p.valve.leak_conductance_exhaust_m3_per_s_pa = 0.0;
  ActuatorState s = InitialState(p);
  s.pressure_a_pa = 1.5e5;
  s.pressure_b_pa = 2.5e5;
  const auto total_air = [&](const ActuatorState& x) {
    const ChamberAirMass m = AirMass(p, x, kMid);
    return m.a_kg + m.b_kg + LineAirMass_kg(p.supply, p.thermo, x.supply_pressure_pa);
  };
  const double m0 = total_air(s);
  double regulator = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const StepResult r = Advance(p, s, 0.0, kMid, 0.0, kDt);
    EXPECT_NEAR(r.mean_supply_draw_kg_per_s, r.mean_flows.a_kg_per_s + r.mean_flows.b_kg_per_s,
                1e-15);
    regulator += r.mean_regulator_flow_kg_per_s * kDt;
    s = r.state;
  }
  EXPECT_GT(regulator, 0.25 * m0);
  EXPECT_NEAR(total_air(s) - m0, regulator, 1e-11 * m0);
}

TEST(SupplyLine, PressureSagsWhileAChamberFillsAndRecoversAfter) {
  const ActuatorParams ideal;
  const ActuatorParams line = WithLine();
  ActuatorState a = InitialState(ideal);
  ActuatorState b = InitialState(line);
  a.spool = b.spool = 1.0;
  double lowest = b.supply_pressure_pa;
  double pa_ideal_20ms = 0.0;
  double pa_line_20ms = 0.0;
  StepResult last;
  const int n = static_cast<int>(2.0 / kDt);
  for (int i = 0; i < n; ++i) {
    a = Advance(ideal, a, 5.0, kMid, 0.0, kDt).state;
    last = Advance(line, b, 5.0, kMid, 0.0, kDt);
    b = last.state;
    lowest = std::min(lowest, b.supply_pressure_pa);
    if (i == static_cast<int>(0.02 / kDt)) {
      pa_ideal_20ms = a.pressure_a_pa;
      pa_line_20ms = b.pressure_a_pa;
    }
  }
  // the full-open valve (0.024 kg/s at P0) draws more than the regulator delivers
  // choked (2e-8 * 1.185 * 6e5 = 0.014 kg/s): the 0.5 l line sags by tenths of a bar
  // while A (0.2 l) fills, and A fills slower than from the ideal supply
  EXPECT_LT(lowest, 5.8e5);
  EXPECT_GT(lowest, 5.0e5);
  EXPECT_LT(pa_line_20ms, pa_ideal_20ms - 1.0e4);
  // once A is full the line is back near the set pressure: it stays below by the drop
  // that passes the steady leaks through the regulator (its laminar end), and A with it
  EXPECT_NEAR(last.mean_regulator_flow_kg_per_s, last.mean_supply_draw_kg_per_s,
              1e-3 * last.mean_supply_draw_kg_per_s);
  EXPECT_GT(last.mean_supply_draw_kg_per_s, 1e-4);  // the P->B leak into the vented B
  EXPECT_LT(b.supply_pressure_pa, line.valve.supply_pressure_pa);
  EXPECT_NEAR(b.supply_pressure_pa, line.valve.supply_pressure_pa,
              2e-3 * line.valve.supply_pressure_pa);
  EXPECT_NEAR(b.pressure_a_pa, a.pressure_a_pa, 2e-3 * line.valve.supply_pressure_pa);
}

TEST(SupplyLine, AStiffLargeLineIsTheIdealSupply) {
  ActuatorParams line = WithLine();
  line.supply.volume_m3 = 1.0;
  line.supply.regulator_conductance_m3_per_s_pa = 1.0e-4;
  const ActuatorParams ideal;
  ActuatorState a = InitialState(ideal);
  ActuatorState b = InitialState(line);
  double worst_pa = 0.0;
  for (int i = 0; i < 4000; ++i) {
    const double u = 4.0 * std::sin(i * 0.004);
    a = Advance(ideal, a, u, kMid, 0.0, kDt).state;
    b = Advance(line, b, u, kMid, 0.0, kDt).state;
    worst_pa = std::max(worst_pa, std::fabs(a.pressure_a_pa - b.pressure_a_pa));
  }
  EXPECT_LT(worst_pa, 10.0);
  EXPECT_NEAR(b.supply_pressure_pa, 6.0e5, 10.0);
}

TEST(SupplyLine, DerivativeIsTheLinesMassBalance) {
  // mid-fill: the line at 5.5 bar, A filling through the open valve
  const ActuatorParams p = WithLine();
  ActuatorState s = InitialState(p);
  s.spool = 0.6;
  s.supply_pressure_pa = 5.5e5;
  const ActuatorRates r = Derivative(p, s, 3.0, kMid, 0.0);
  const double regulator =
      RegulatorFlow(p.supply, p.valve, p.thermo, s.supply_pressure_pa).mass_flow_kg_per_s;
  EXPECT_GT(r.pressure_a_pa_per_s, 0.0);
  const double capacity = LineAirMass_kg(p.supply, p.thermo, 1.0);
  // one short step of Advance moves p_s at the rate the derivative gives
  const double h = 1e-7;
  const StepResult step = Advance(p, s, 3.0, kMid, 0.0, h);
  EXPECT_NEAR((step.state.supply_pressure_pa - s.supply_pressure_pa) / h,
              r.supply_pressure_pa_per_s, 1e-4 * std::fabs(r.supply_pressure_pa_per_s));
  EXPECT_NEAR(r.supply_pressure_pa_per_s * capacity, regulator - step.mean_supply_draw_kg_per_s,
              1e-5 * std::fabs(r.supply_pressure_pa_per_s * capacity));
  // and the ideal supply has none
  EXPECT_EQ(Derivative(ActuatorParams{}, s, 3.0, kMid, 0.0).supply_pressure_pa_per_s, 0.0);
}

TEST(SupplyLine, RegulatorFlowFollowsIso6358FromTheSetPressure) {
  const ActuatorParams p = WithLine();
  // line at 1.5 bar (ratio 0.25 < b = 0.3): the regulator is choked, q = C rho0 p_set
  const OrificeFlow q = RegulatorFlow(p.supply, p.valve, p.thermo, 1.5e5);
  EXPECT_NEAR(q.mass_flow_kg_per_s, 2.0e-8 * 1.185 * 6.0e5, 1e-12);
  EXPECT_EQ(RegulatorFlow(p.supply, p.valve, p.thermo, 6.0e5).mass_flow_kg_per_s, 0.0);
}

TEST(SupplyLine, RejectsATinyLineAndTheLinearValve) {
  ActuatorParams p = WithLine();
  p.supply.volume_m3 = 1.0e-5;
  EXPECT_THROW(Validate(p), InputError);
  p = WithLine();
  p.supply.regulator_conductance_m3_per_s_pa = 0.0;
  EXPECT_THROW(Validate(p), InputError);
  p = WithLine();
  p.valve.flow_model = ValveFlowModel::kLinear;
  EXPECT_THROW(Validate(p), InputError);
  p.supply.model = SupplyModel::kIdeal;
  p.supply.volume_m3 = 0.0;  // unused by the ideal supply
  EXPECT_NO_THROW(Validate(p));
}

}  // namespace
}  // namespace pneumarm::pneumatics
