#include "pneumarm/sim/pneumatic_actuator.hpp"

#include <gtest/gtest.h>
#include <mujoco/mujoco.h>

#include <algorithm>
#include <cmath>
#include <cstring>
#include <memory>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "../support/inline_mjcf.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sim {
namespace {

// a single hinge with the pneumatic actuator block; R_p = 0.1 m and the armature
// 0.99 kg m^2 (plus 0.004 of the bar) give m_E = M[0,0] / R_p^2 = 99.4 kg
std::string ArmXml(const std::string& actuators, const std::string& range = "-2.25 2.25",
                   const std::string& integrator = "Euler") {
  return R"(<mujoco>
  <compiler angle="radian"/>
  <option timestep="0.00045" integrator=")" +
         integrator + R"("/>
  <custom><numeric name="pneumarm_pneumatics" size="64"/></custom>
  <worldbody>
    <body>
      <joint name="joint1" type="hinge" axis="0 0 1" range=")" +
         range + R"(" limited="true" armature="0.99"/>
      <geom type="box" size="0.1 0.01 0.01" pos="0.1 0 0" mass="0.3" contype="0" conaffinity="0"/>
    </body>
  </worldbody>
  <actuator>)" +
         actuators + R"(</actuator>
</mujoco>)";
}

const char* kBlock = R"(
    <general name="cylinder" joint="joint1" gear="0.1" gaintype="user" biastype="user"
             ctrllimited="true" ctrlrange="-5 5"/>
    <general name="cylinder_spool" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_spool_rate" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_pressure_a" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_pressure_b" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_temperature_a" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_temperature_b" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_bristle" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_spool_reference" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_supply_pressure" joint="joint1" gear="0" dyntype="user" gainprm="0"/>
    <general name="cylinder_piston_position" joint="joint1" gear="0" dyntype="user"
             gainprm="0"/>)";

using ModelPtr = pneumarm::testing::MjModelPtr;
using DataPtr = pneumarm::testing::MjDataPtr;

// compiles an inline MJCF; fails the test on a compile error or warning
ModelPtr Compile(const std::string& xml) {
  return pneumarm::testing::CompileInlineMjcf(xml, "arm.xml", /*no_warnings=*/true);
}

void ExpectNoWarnings(const mjData* d) {
  for (int i = 0; i < mjNWARNING; ++i) EXPECT_EQ(d->warning[i].number, 0) << "warning " << i;
}

class PneumaticActuatorSim : public ::testing::Test {
 protected:
  void SetUp() override { EnsurePneumaticCallbacks(); }

  ModelPtr Load(const pneumatics::ActuatorParams& p = {}) {
    ModelPtr m = Compile(ArmXml(kBlock));
    WritePneumaticParams(m.get(), p);
    return m;
  }
};

std::string LayoutErrorOf(const std::string& actuators, const std::string& range = "-2.25 2.25") {
  ModelPtr m = Compile(ArmXml(actuators, range));
  try {
    WritePneumaticParams(m.get(), pneumatics::ActuatorParams{});
  } catch (const InputError& e) {
    return e.what();
  }
  ADD_FAILURE() << "layout accepted:\n" << actuators;
  return "";
}

TEST_F(PneumaticActuatorSim, RejectsWrongLayouts) {
  std::string swapped = kBlock;
  const std::string a = "cylinder_pressure_a";
  const std::string b = "cylinder_pressure_b";
  swapped.replace(swapped.find(a), a.size(), "cylinder_pressure_x");
  swapped.replace(swapped.find(b), b.size(), a);
  swapped.replace(swapped.find("cylinder_pressure_x"), a.size(), b);
  EXPECT_NE(LayoutErrorOf(swapped).find("cylinder_pressure_a"), std::string::npos);
  // the cylinder itself must be stateless
  std::string stateful = kBlock;
  stateful.replace(stateful.find("gaintype=\"user\""), 0, "dyntype=\"user\" ");
  EXPECT_NE(LayoutErrorOf(stateful).find("stateless"), std::string::npos);
  // a missing holder
  std::string missing = kBlock;
  const std::size_t at = missing.find("<general name=\"cylinder_bristle\"");
  missing.erase(at, missing.find("/>", at) + 2 - at);
  EXPECT_NE(LayoutErrorOf(missing).find("cylinder_bristle"), std::string::npos);
  // another actuator with user callbacks
  EXPECT_NE(LayoutErrorOf(std::string(kBlock) +
                          R"(<general name="other" joint="joint1" dyntype="user" gainprm="1"/>)")
                .find("other"),
            std::string::npos);
  // a joint range beyond the stroke (0.1 m * 2.5 rad > 0.225 m)
  EXPECT_NE(LayoutErrorOf(kBlock, "-2.5 2.5").find("stroke"), std::string::npos);
  // a parameter block that is not written cannot be read
  ModelPtr m = Compile(ArmXml(kBlock));
  EXPECT_FALSE(HasPneumatics(m.get()));
  EXPECT_THROW(ReadPneumaticParams(m.get()), InputError);
}

TEST_F(PneumaticActuatorSim, ParametersRoundTripThroughTheModel) {
  pneumatics::ActuatorParams p;
  p.valve.flow_model = pneumatics::ValveFlowModel::kLinear;
  p.valve.spool_order = 2;
  p.thermo.model = pneumatics::ThermoModel::kEnergy;
  p.friction.model = pneumatics::FrictionModel::kStribeck;
  p.friction.static_n = 47.5;
  p.substeps = 7;
  ModelPtr m = Load(p);
  const pneumatics::ActuatorParams q = ReadPneumaticParams(m.get());
  EXPECT_EQ(q.valve.flow_model, p.valve.flow_model);
  EXPECT_EQ(q.valve.spool_order, 2);
  EXPECT_EQ(q.thermo.model, p.thermo.model);
  EXPECT_EQ(q.friction.model, p.friction.model);
  EXPECT_EQ(q.friction.static_n, 47.5);
  EXPECT_EQ(q.substeps, 7);
  EXPECT_EQ(q.valve.leak_conductance_exhaust_m3_per_s_pa,
            p.valve.leak_conductance_exhaust_m3_per_s_pa);
}

TEST_F(PneumaticActuatorSim, OneStepIsTheSubSteppedPneumaticUpdate) {
  const pneumatics::ActuatorParams p;
  ModelPtr m = Load(p);
  DataPtr d(mj_makeData(m.get()));
  d->qpos[0] = 0.3;
  InitialisePneumaticState(m.get(), d.get());
  d->qvel[0] = -0.4;
  d->ctrl[0] = 3.0;
  mj_forward(m.get(), d.get());
  const pneumatics::ActuatorState s0 = GetPneumaticState(m.get(), d.get());
  const double y = 0.5 * pneumatics::Stroke_m(p.cylinder) + 0.1 * 0.3;
  EXPECT_DOUBLE_EQ(PistonPosition_m(m.get(), d.get()), y);
  // the cylinder's force is the piston force, its joint torque gear times it
  const double force = pneumatics::PistonForce_n(p, s0, -0.04);
  EXPECT_DOUBLE_EQ(d->actuator_force[0], force);
  EXPECT_NEAR(d->qfrc_actuator[0], 0.1 * force, 1e-12);
  for (int i = 1; i < m->nu; ++i) EXPECT_EQ(d->actuator_force[i], 0.0);
  const double dt = m->opt.timestep;
  const pneumatics::ActuatorState advanced = pneumatics::Advance(p, s0, 3.0, y, -0.04, dt).state;
  mj_step(m.get(), d.get());
  // the step assumed the piston at y + v0 dt; it is where MuJoCo's Euler put it
  const double y1 = PistonPosition_m(m.get(), d.get());
  EXPECT_NE(y1, y - 0.04 * dt);
  const pneumatics::ActuatorState expected = pneumatics::Recompress(p, advanced, y - 0.04 * dt, y1);
  const pneumatics::ActuatorState s1 = GetPneumaticState(m.get(), d.get());
  EXPECT_NEAR(s1.spool, expected.spool, 1e-15);
  EXPECT_NEAR(s1.pressure_a_pa, expected.pressure_a_pa, 1e-9);
  EXPECT_NEAR(s1.pressure_b_pa, expected.pressure_b_pa, 1e-9);
  EXPECT_NEAR(s1.bristle_m, expected.bristle_m, 1e-18);
  EXPECT_NE(s1.pressure_a_pa, s0.pressure_a_pa);
  ExpectNoWarnings(d.get());
}

// the stuck piston (valve centred, mid-stroke) kicked at 0.2 mm/s rings on the LuGre
// bristle spring: sigma0 = 1e6 N/m against m_E = 99.4 kg, 16 Hz. Returns the amplitude's
// ratio over one period, from the piston's largest excursions in the 1st and 4th period
double PreslidingDecayPerPeriod(pneumatics::PistonCoupling coupling, double timestep_s) {
  pneumatics::ActuatorParams p;
  p.coupling = coupling;
  ModelPtr m = Compile(ArmXml(kBlock));
  m->opt.timestep = timestep_s;
  WritePneumaticParams(m.get(), p);
  DataPtr d(mj_makeData(m.get()));
  InitialisePneumaticState(m.get(), d.get());
  d->qvel[0] = 2e-4 / 0.1;
  const double m_e = 99.4;
  const double period_s = 2.0 * M_PI / std::sqrt(p.friction.bristle_stiffness_n_per_m / m_e);
  std::vector<double> peak(4, 0.0);
  const double y0 = PistonPosition_m(m.get(), d.get());
  while (d->time < 4.0 * period_s) {
    const int k = static_cast<int>(d->time / period_s);
    peak[k] = std::max(peak[k], std::abs(PistonPosition_m(m.get(), d.get()) - y0));
    mj_step(m.get(), d.get());
  }
  ExpectNoWarnings(d.get());
  return std::cbrt(peak[3] / peak[0]);
}

// the same ratio for the bare LuGre oscillator, m_E on the friction alone, integrated at
// 1 us (the chambers' spring, 2.5e3 N/m at mid-stroke, is left out)
double LuGreOscillatorDecayPerPeriod() {
  const pneumatics::FrictionParams f;
  const double m_e = 99.4;
  const double h = 1e-6;
  const double period_s = 2.0 * M_PI / std::sqrt(f.bristle_stiffness_n_per_m / m_e);
  double x = 0.0;
  double v = 2e-4;
  double z = 0.0;
  std::vector<double> peak(4, 0.0);
  for (double t = 0.0; t < 4.0 * period_s; t += h) {
    const int k = static_cast<int>(t / period_s);
    peak[k] = std::max(peak[k], std::abs(x));
    const double rate = pneumatics::BristleRate_m_per_s(f, z, v);
    v -= h * pneumatics::FrictionForce_n(f, z, v) / m_e;
    x += h * v;
    z += h * rate;
  }
  return std::cbrt(peak[3] / peak[0]);
}

// the position coupling keeps the bristle spring's damping at a physics step of one
// control period: without it the bristle lags the piston by dt v, a negative damping of
// about sigma0 dt (1800 N s/m at 1.8 ms against sigma1 + C_f = 3267 N s/m)
TEST_F(PneumaticActuatorSim, PositionCouplingKeepsThePreslidingDampingAtLongSteps) {
  using pneumatics::PistonCoupling;
  // 0.41: LuGre's own sigma0 |v| z / g(v) term takes some of sigma1's damping (linear,
  // the ratio would be exp(-2 pi 0.164 / sqrt(1 - 0.164^2)) = 0.35)
  const double reference = LuGreOscillatorDecayPerPeriod();
  EXPECT_NEAR(PreslidingDecayPerPeriod(PistonCoupling::kPosition, 1.125e-4), reference, 0.02);
  EXPECT_NEAR(PreslidingDecayPerPeriod(PistonCoupling::kPosition, 0.9e-3), reference, 0.02);
  EXPECT_NEAR(PreslidingDecayPerPeriod(PistonCoupling::kPosition, 1.8e-3), reference, 0.02);
  // the lag's damping deficit, which the coupling removes: 0.54 at 0.9 ms, 0.72 at 1.8 ms
  EXPECT_GT(PreslidingDecayPerPeriod(PistonCoupling::kStartVelocity, 0.9e-3), reference + 0.1);
  EXPECT_GT(PreslidingDecayPerPeriod(PistonCoupling::kStartVelocity, 1.8e-3), reference + 0.25);
}

// full valve opening back and forth over the whole stroke, from next to the dead volume
// of chamber A to the end stop of B and back; returns the worst relative air-mass error
double SweepTheStroke(const pneumatics::ActuatorParams& p, double* p_min, double* p_max,
                      const std::string& integrator = "Euler") {
  ModelPtr m = Compile(ArmXml(kBlock, "-2.25 2.25", integrator));
  WritePneumaticParams(m.get(), p);
  DataPtr d(mj_makeData(m.get()));
  d->qpos[0] = -2.24;  // y = 1 mm
  InitialisePneumaticState(m.get(), d.get());
  *p_min = 1e9;
  *p_max = 0.0;
  double in_a = 0.0;
  double in_b = 0.0;
  mj_forward(m.get(), d.get());
  const pneumatics::ChamberAirMass m0 = ReadPneumaticActuator(m.get(), d.get()).air_mass;
  double y_max = 0.0;
  double y_min = 1.0;
  for (int i = 0; i < static_cast<int>(3.0 / m->opt.timestep); ++i) {
    d->ctrl[0] = i * m->opt.timestep < 1.5 ? 5.0 : -5.0;
    const PneumaticReadout r = ReadPneumaticActuator(m.get(), d.get());
    in_a += r.step_flows.a_kg_per_s * m->opt.timestep;
    in_b += r.step_flows.b_kg_per_s * m->opt.timestep;
    mj_step(m.get(), d.get());
    const pneumatics::ActuatorState s = GetPneumaticState(m.get(), d.get());
    if (!std::isfinite(s.pressure_a_pa) || !std::isfinite(s.pressure_b_pa)) return 1.0;
    *p_min = std::min({*p_min, s.pressure_a_pa, s.pressure_b_pa});
    *p_max = std::max({*p_max, s.pressure_a_pa, s.pressure_b_pa});
    y_max = std::max(y_max, PistonPosition_m(m.get(), d.get()));
    y_min = std::min(y_min, PistonPosition_m(m.get(), d.get()));
  }
  EXPECT_GT(y_max, 0.44);  // reached the far end of the stroke ...
  EXPECT_LT(y_min, 0.01);  // ... and came back
  ExpectNoWarnings(d.get());
  const pneumatics::ChamberAirMass m1 = ReadPneumaticActuator(m.get(), d.get()).air_mass;
  return std::max(std::fabs(m1.a_kg - m0.a_kg - in_a) / m0.a_kg,
                  std::fabs(m1.b_kg - m0.b_kg - in_b) / m0.b_kg);
}

TEST_F(PneumaticActuatorSim, FullOpeningOverTheWholeStrokeIsStableAndBalanced) {
  // every shipped model: energy, polytropic n = 1.4 (robot.yaml) and isothermal n = 1
  for (double n : {0.0, 1.4, 1.0}) {
    pneumatics::ActuatorParams p;
    p.thermo.model = n == 0.0 ? pneumatics::ThermoModel::kEnergy : pneumatics::ThermoModel::kPolytropic;
    if (n > 0.0) p.thermo.polytropic_exponent = n;
    double p_min = 0.0;
    double p_max = 0.0;
    const double mass_error = SweepTheStroke(p, &p_min, &p_max);
    EXPECT_GT(p_min, 0.99 * p.valve.exhaust_pressure_pa);
    EXPECT_LE(p_max, p.valve.supply_pressure_pa);
    // exact: the recompression at the step start keeps the air mass (see the header)
    EXPECT_LT(mass_error, 3e-11);
  }
}

TEST_F(PneumaticActuatorSim, RefusesIntegratorsOtherThanEuler) {
  // RK4 blends the callbacks' per-step act change over its stages; the implicit
  // integrator breaks the recompression's air-mass balance (a relative error of 8.5,
  // not 3e-11, on the sweep of FullOpeningOverTheWholeStrokeIsStableAndBalanced)
  for (const char* integrator : {"RK4", "implicit"}) {
    ModelPtr m = Compile(ArmXml(kBlock, "-2.25 2.25", integrator));
    try {
      WritePneumaticParams(m.get(), pneumatics::ActuatorParams{});
      ADD_FAILURE() << integrator << " accepted";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find(std::string("integrator \"") + integrator + "\""),
                std::string::npos)
          << e.what();
    }
    EXPECT_FALSE(HasPneumatics(m.get()));
  }
}

TEST_F(PneumaticActuatorSim, StateSlotsHoldOnlyPhysicalValues) {
  pneumatics::ActuatorParams p;
  p.thermo.model = pneumatics::ThermoModel::kEnergy;
  ModelPtr m = Load(p);
  DataPtr d(mj_makeData(m.get()));
  d->qpos[0] = -1.0;
  InitialisePneumaticState(m.get(), d.get());
  // the last holder is the piston position the chamber state refers to [m], no marker
  EXPECT_DOUBLE_EQ(d->act[m->na - 1], PistonPosition_m(m.get(), d.get()));
  for (int i = 0; i < m->na; ++i) EXPECT_GE(d->act[i], 0.0) << "act " << i;
  EXPECT_EQ(PressureA_pa(m.get(), d.get()), p.thermo.initial_pressure_pa);
  // moving joint1 after setting the state recompresses the chambers at constant mass:
  // the piston moves towards B, A expands
  const pneumatics::ChamberAirMass before = ReadPneumaticActuator(m.get(), d.get()).air_mass;
  d->qpos[0] = 1.0;
  const pneumatics::ChamberAirMass after = ReadPneumaticActuator(m.get(), d.get()).air_mass;
  EXPECT_NEAR(after.a_kg, before.a_kg, 1e-12 * before.a_kg);
  EXPECT_NEAR(after.b_kg, before.b_kg, 1e-12 * before.b_kg);
  EXPECT_LT(PressureA_pa(m.get(), d.get()), p.thermo.initial_pressure_pa);
  EXPECT_GT(PressureB_pa(m.get(), d.get()), p.thermo.initial_pressure_pa);
}

TEST_F(PneumaticActuatorSim, ValveSeesTheCommandClampedToItsRange) {
  ModelPtr m = Load();
  const auto step_with = [&](double ctrl) {
    DataPtr d(mj_makeData(m.get()));
    InitialisePneumaticState(m.get(), d.get());
    d->ctrl[0] = ctrl;
    EXPECT_EQ(ReadPneumaticActuator(m.get(), d.get()).valve_command_v, std::clamp(ctrl, -5.0, 5.0));
    for (int i = 0; i < 20; ++i) mj_step(m.get(), d.get());
    return std::vector<double>(d->act, d->act + m->na);
  };
  EXPECT_EQ(step_with(100.0), step_with(5.0));
  EXPECT_EQ(step_with(-1e9), step_with(-5.0));
  EXPECT_NE(step_with(4.0), step_with(5.0));
  // without ctrllimited the valve's own +-max_command_v bounds it
  std::string unlimited = kBlock;
  const std::string limits = R"(ctrllimited="true" ctrlrange="-5 5")";
  unlimited.erase(unlimited.find(limits), limits.size());
  ModelPtr u = Compile(ArmXml(unlimited));
  WritePneumaticParams(u.get(), pneumatics::ActuatorParams{});
  DataPtr d(mj_makeData(u.get()));
  InitialisePneumaticState(u.get(), d.get());
  d->ctrl[0] = 100.0;
  EXPECT_EQ(ReadPneumaticActuator(u.get(), d.get()).valve_command_v,
            pneumatics::ActuatorParams{}.valve.max_command_v);
}

TEST_F(PneumaticActuatorSim, OtherModelsKeepMujocosUserDefaults) {
  // a model without the pneumatic block: a user-gain actuator gets MuJoCo's gain 1
  ModelPtr m = Compile(ArmXml(R"(<general name="motor" joint="joint1" gaintype="user"/>)"));
  ASSERT_FALSE(HasPneumatics(m.get()));
  DataPtr d(mj_makeData(m.get()));
  d->ctrl[0] = 2.5;
  mj_forward(m.get(), d.get());
  EXPECT_DOUBLE_EQ(d->actuator_force[0], 2.5);
  ExpectNoWarnings(d.get());
}

// the callbacks remember where the parameter block was found: models whose block sits
// at another numeric id, or that have none, stepped in turn on one thread, each still
// get their own
TEST_F(PneumaticActuatorSim, ModelsWithTheBlockElsewhereOrNoneAlternateOnOneThread) {
  pneumatics::ActuatorParams stiff;
  stiff.friction.coulomb_n = 30.0;
  ModelPtr first = Load();
  std::string xml = ArmXml(kBlock);
  const std::string custom = "<custom>";
  xml.replace(xml.find(custom), custom.size(), custom + R"(<numeric name="other" size="2"/>)");
  ModelPtr shifted = Compile(xml);
  WritePneumaticParams(shifted.get(), stiff);
  ModelPtr none = Compile(ArmXml(R"(<general name="motor" joint="joint1" gaintype="user"/>)"));
  for (int round = 0; round < 3; ++round) {
    EXPECT_EQ(ReadPneumaticParams(first.get()).friction.coulomb_n, 25.0);
    EXPECT_EQ(ReadPneumaticParams(shifted.get()).friction.coulomb_n, 30.0);
    EXPECT_FALSE(HasPneumatics(none.get()));
    DataPtr d(mj_makeData(none.get()));
    d->ctrl[0] = 2.5;
    mj_forward(none.get(), d.get());
    EXPECT_DOUBLE_EQ(d->actuator_force[0], 2.5);
  }
}

TEST_F(PneumaticActuatorSim, SharedModelOnThreadsIsBitIdenticalToSequentialRuns) {
  ModelPtr m = Load();
  const int runs = 4;
  const int steps = 1500;
  const auto run = [&](int k, std::vector<double>* out) {
    // the piston moves and hits its stops, so the recompression is exercised too
    DataPtr d(mj_makeData(m.get()));
    InitialisePneumaticState(m.get(), d.get());
    for (int i = 0; i < steps; ++i) {
      d->ctrl[0] = 4.0 * std::sin(0.01 * (k + 1) * i);
      mj_step(m.get(), d.get());
    }
    out->assign(d->act, d->act + m->na);
    out->push_back(d->qpos[0]);
    out->push_back(d->qvel[0]);
  };
  std::vector<std::vector<double>> sequential(runs);
  for (int k = 0; k < runs; ++k) run(k, &sequential[k]);
  std::vector<std::vector<double>> parallel(runs);
  std::vector<std::thread> threads;
  for (int k = 0; k < runs; ++k) threads.emplace_back(run, k, &parallel[k]);
  for (auto& t : threads) t.join();
  for (int k = 0; k < runs; ++k) {
    ASSERT_EQ(parallel[k].size(), sequential[k].size());
    EXPECT_EQ(std::memcmp(parallel[k].data(), sequential[k].data(),
                          sequential[k].size() * sizeof(double)),
              0)
        << "run " << k;
  }
  EXPECT_NE(sequential[0], sequential[1]);
}

// an application's own control callback (does nothing)
void ForeignControl(const mjModel*, mjData*) {}

// 100 steps of the pneumatic arm from the same state, under full valve: the piston's
// position after them (the force path works only with the callbacks in place)
double PistonAfterSteps(const mjModel* m) {
  DataPtr d(mj_makeData(m));
  InitialisePneumaticState(m, d.get());
  d->ctrl[0] = 3.0;
  for (int k = 0; k < 100; ++k) mj_step(m, d.get());
  return PistonPosition_m(m, d.get());
}

TEST(PneumaticCallbacks, TwoThreadsEnsuringWhileAThirdStepsAgree) {
  EnsurePneumaticCallbacks();
  ModelPtr m = Compile(ArmXml(kBlock));
  WritePneumaticParams(m.get(), pneumatics::ActuatorParams{});
  const double reference = PistonAfterSteps(m.get());
  ASSERT_GT(std::fabs(reference - 0.5 * pneumatics::Stroke_m(pneumatics::CylinderParams{})), 1e-4)
      << "the valve moved nothing: no piston force";
  // two threads build models and ensure the callbacks over and over while a third steps:
  // the callbacks never change under the stepping thread, every run gives the same bits
  std::vector<double> stepped(20, 0.0);
  std::thread stepper([&] {
    for (double& y : stepped) y = PistonAfterSteps(m.get());
  });
  const auto ensure = [] {
    for (int k = 0; k < 200; ++k) EnsurePneumaticCallbacks();
  };
  std::thread a(ensure), b(ensure);
  a.join();
  b.join();
  stepper.join();
  for (double y : stepped) EXPECT_EQ(y, reference);
}

TEST(PneumaticCallbacks, AnApplicationsCallbacksAreNotReplaced) {
  EnsurePneumaticCallbacks();
  mjfGeneric ours = mjcb_control;
  mjcb_control = ForeignControl;
  try {
    EnsurePneumaticCallbacks();
    ADD_FAILURE() << "an application's mjcb_control was replaced without a word";
  } catch (const std::logic_error& e) {
    EXPECT_NE(std::string(e.what()).find("mjcb_control"), std::string::npos) << e.what();
  }
  EXPECT_EQ(mjcb_control, ForeignControl);  // left as the application set it
  // with none set at all they are installed
  mjcb_control = nullptr;
  mjcb_act_dyn = nullptr;
  mjcb_act_gain = nullptr;
  mjcb_act_bias = nullptr;
  EnsurePneumaticCallbacks();
  EXPECT_EQ(mjcb_control, ours);
  EXPECT_NE(mjcb_act_bias, nullptr);
}

}  // namespace
}  // namespace pneumarm::sim
