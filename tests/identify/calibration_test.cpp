// The rig calibration's pieces: the unknowns applied to the plant, the Table 3
// objective, and the written profile read back.

#include "pneumarm/identify/calibration.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <limits>
#include <sstream>
#include <stdexcept>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/pneumatics/valve.hpp"
#include "pneumarm/sim/robot_config.hpp"

namespace pneumarm::identify {
namespace {

std::vector<double> Starts(const std::vector<CalibrationUnknown>& u) {
  std::vector<double> v;
  for (const CalibrationUnknown& x : u) v.push_back(x.start);
  return v;
}

TEST(Calibration, AtMostFiveUnknownsEachStartingInsideItsBounds) {
  const std::vector<CalibrationUnknown> u = RigUnknowns();
  ASSERT_LE(u.size(), 5u);
  for (const CalibrationUnknown& x : u) {
    EXPECT_LT(x.lower, x.upper) << x.name;
    EXPECT_GE(x.start, x.lower) << x.name;
    EXPECT_LE(x.start, x.upper) << x.name;
    EXPECT_FALSE(x.bounds_source.empty()) << x.name;
  }
}

TEST(Calibration, FlowGainScaleScalesTheValveGainAndKeepsTheCentredEquilibrium) {
  const pneumatics::ActuatorParams nominal;
  const std::vector<CalibrationUnknown> u = RigUnknowns();
  std::vector<double> v = Starts(u);
  v[0] = 0.4;
  const pneumatics::ActuatorParams p = ApplyUnknowns(nominal, u, v);
  const double t = 293.15;
  // the small-signal flow gain just outside the dead zone scales by exactly 0.4
  EXPECT_NEAR(pneumatics::IsoFlowGain_kg_per_s_v(p.valve, 3.85e5, t) /
                  pneumatics::IsoFlowGain_kg_per_s_v(nominal.valve, 3.85e5, t),
              0.4, 1e-12);
  // the leaks scale with the edges, so the centred valve still balances at P0: the
  // net leak flow into a chamber at P0 scales by 0.4 too (it stays near zero)
  const pneumatics::PortFlow leak_nominal =
      pneumatics::ChamberPortFlow(nominal.valve, 0.0, 0.0, 3.85e5, t, t);
  const pneumatics::PortFlow leak = pneumatics::ChamberPortFlow(p.valve, 0.0, 0.0, 3.85e5, t, t);
  EXPECT_NEAR(leak.mass_flow_kg_per_s, 0.4 * leak_nominal.mass_flow_kg_per_s, 1e-15);
  EXPECT_EQ(p.valve.flow_gain_kg_per_s_v, 0.4 * nominal.valve.flow_gain_kg_per_s_v);
}

TEST(Calibration, FrictionDelayAndDeadZoneLandWhereThePlantReadsThem) {
  const std::vector<CalibrationUnknown> u = RigUnknowns();
  const std::vector<double> v = {0.5, 40.0, 2.0, 0.006, 0.06};
  const pneumatics::ActuatorParams p = ApplyUnknowns(pneumatics::ActuatorParams{}, u, v);
  EXPECT_EQ(p.friction.coulomb_n, 40.0);
  EXPECT_EQ(p.friction.static_n, 80.0);
  EXPECT_EQ(p.loop_delay_s, 0.006);
  EXPECT_EQ(p.valve.dead_zone_fraction, 0.06);
  EXPECT_EQ(p.valve.dead_zone_negative_fraction, 0.06);
  // out of bounds and wrong counts are refused
  std::vector<double> bad = v;
  bad[3] = 0.05;
  EXPECT_THROW(ApplyUnknowns(pneumatics::ActuatorParams{}, u, bad), InputError);
  EXPECT_THROW(ApplyUnknowns(pneumatics::ActuatorParams{}, u, {0.5}), InputError);
}

TEST(Calibration, TheHysteresisSetFitsThePlayInPlaceOfTheFrictionRatio) {
  const std::vector<CalibrationUnknown> u = RigUnknownsWithHysteresis();
  ASSERT_EQ(u.size(), 5u);
  ASSERT_EQ(u[2].name, "hysteresis_fraction");
  EXPECT_EQ(u[2].lower, 0.0);
  EXPECT_EQ(u[2].upper, 0.01);  // the datasheet class of position-controlled spool valves
  for (const CalibrationUnknown& x : u) EXPECT_NE(x.name, "static_to_coulomb_ratio");
  pneumatics::ActuatorParams base;
  base.friction.coulomb_n = 25.0;
  base.friction.static_n = 40.0;
  const pneumatics::ActuatorParams p = ApplyUnknowns(base, u, {0.5, 30.0, 0.004, 0.006, 0.06});
  EXPECT_EQ(p.valve.hysteresis_fraction, 0.004);
  // F_s follows F_c at the base's ratio, 1.6
  EXPECT_EQ(p.friction.coulomb_n, 30.0);
  EXPECT_NEAR(p.friction.static_n, 48.0, 1e-12);
  EXPECT_EQ(p.loop_delay_s, 0.006);
  // a play wider than the datasheet class is refused
  EXPECT_THROW(ApplyUnknowns(base, u, {0.5, 30.0, 0.02, 0.006, 0.06}), InputError);
}

experiment::PaperTable3 Paper134() {
  experiment::PaperTable3 paper;
  paper.rows.push_back({{"134", "ppva"}, 0.57, 0.24, 5.42, 4.61});
  paper.rows.push_back({{"134", "spva"}, 0.69, 0.26, 5.52, 4.63});
  return paper;
}

TEST(Calibration, ObjectiveIsZeroOnThePapersFiguresAndScaleFree) {
  const experiment::PaperTable3 paper = Paper134();
  const std::vector<experiment::RunKey> rows = {{"134", "ppva"}, {"134", "spva"}};
  experiment::MetricsByRun ours;
  for (const experiment::PaperTable3Row& r : paper.rows) {
    experiment::RunMetrics m;
    m.steady_state_max_mm = r.steady_state_max_mm;
    m.steady_state_avg_mm = r.steady_state_avg_mm;
    m.tracking_max_mm = r.tracking_max_mm;
    m.tracking_avg_mm = r.tracking_avg_mm;
    ours[r.key] = m;
  }
  EXPECT_EQ(Table3Objective(ours, paper, rows), 0.0);
  // twice or half the paper's tracking max in one row costs the same, ln(2)^2
  ours[rows[0]].tracking_max_mm = 2.0 * 5.42;
  const double twice = Table3Objective(ours, paper, rows);
  ours[rows[0]].tracking_max_mm = 0.5 * 5.42;
  EXPECT_NEAR(Table3Objective(ours, paper, rows), twice, 1e-12);
  EXPECT_NEAR(twice, std::log(2.0) * std::log(2.0), 1e-12);
  // a missing run or a zero figure is infinitely bad
  ours[rows[0]].steady_state_avg_mm = 0.0;
  EXPECT_EQ(Table3Objective(ours, paper, rows), std::numeric_limits<double>::infinity());
  ours.erase(rows[1]);
  EXPECT_EQ(Table3Objective(ours, paper, rows), std::numeric_limits<double>::infinity());
}

TEST(Calibration, TheWrittenProfileReadsBackAsTheFittedPlant) {
  std::ifstream in(std::string(PNEUMARM_SOURCE_DIR) + "/config/robot.yaml");
  std::stringstream base;
  base << in.rdbuf();
  const std::vector<CalibrationUnknown> u = RigUnknowns();
  CalibrationResult result;
  result.best.values = {0.37, 33.0, 1.9, 0.0072, 0.061};
  result.best.objective = 0.25;
  result.evaluations = 40;
  result.stop_reason = "evaluation budget used";
  const pneumatics::ActuatorParams nominal;
  const pneumatics::ActuatorParams fitted = ApplyUnknowns(nominal, u, result.best.values);
  const std::string text = RigProfileText(base.str(), u, fitted, result, "pneumarm calibrate");
  config::YamlSection root = config::YamlSection::LoadString(text, "rig.yaml");
  config::YamlSection pn = root.Section("pneumatics");
  const pneumatics::ActuatorParams back = sim::ReadPneumatics(pn);
  EXPECT_NEAR(
      back.valve.sonic_conductance_m3_per_s_pa / nominal.valve.sonic_conductance_m3_per_s_pa, 0.37,
      1e-5);
  EXPECT_NEAR(back.friction.coulomb_n, 33.0, 1e-9);
  EXPECT_NEAR(back.friction.static_n, 62.7, 1e-9);
  EXPECT_NEAR(back.loop_delay_s, 0.0072, 1e-12);
  EXPECT_NEAR(back.valve.dead_zone_fraction, 0.061, 1e-12);
  EXPECT_NEAR(back.valve.dead_zone_negative_fraction, 0.061, 1e-12);
  // the untouched keys keep their nominal values
  EXPECT_EQ(back.valve.supply_pressure_pa, nominal.valve.supply_pressure_pa);
  EXPECT_EQ(back.friction.viscous_n_s_per_m, nominal.friction.viscous_n_s_per_m);
  // the header records the command, the objective and the bounds
  EXPECT_NE(text.find("pneumarm calibrate"), std::string::npos);
  EXPECT_NE(text.find("ln(ours / paper)^2"), std::string::npos);
  EXPECT_NE(text.find("[0.2, 1]"), std::string::npos);
  // the default set leaves the valve's play at the base's (none)
  EXPECT_EQ(back.valve.hysteresis_fraction, 0.0);
  // the hysteresis set writes the fitted play and keeps F_s / F_c at the base's 1.6
  const std::vector<CalibrationUnknown> uh = RigUnknownsWithHysteresis();
  CalibrationResult rh = result;
  rh.best.values = {0.37, 33.0, 0.006, 0.0072, 0.061};
  config::YamlSection base_root = config::YamlSection::LoadString(base.str(), "robot.yaml");
  config::YamlSection base_pn = base_root.Section("pneumatics");
  const pneumatics::ActuatorParams fh =
      ApplyUnknowns(sim::ReadPneumatics(base_pn), uh, rh.best.values);
  const std::string th = RigProfileText(base.str(), uh, fh, rh, "pneumarm calibrate");
  config::YamlSection rig_root = config::YamlSection::LoadString(th, "rig.yaml");
  config::YamlSection rig_pn = rig_root.Section("pneumatics");
  const pneumatics::ActuatorParams bh = sim::ReadPneumatics(rig_pn);
  EXPECT_NEAR(bh.valve.hysteresis_fraction, 0.006, 1e-12);
  EXPECT_NEAR(bh.friction.static_n / bh.friction.coulomb_n, 1.6, 1e-5);
  EXPECT_NE(th.find("hysteresis_fraction = 0.006 -  [0, 0.01]"), std::string::npos);
  // a base without a key to set is refused, naming it
  try {
    RigProfileText("pneumatics:\n  substeps: 4\n", u, fitted, result, "c");
    FAIL() << "accepted a base profile without the keys";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("sonic_conductance_m3_per_s_pa"), std::string::npos);
  }
}

}  // namespace
}  // namespace pneumarm::identify
