#include "pneumarm/sweep/robustness_study.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <stdexcept>

#include "pneumarm/input_error.hpp"
#include "../support/files.hpp"

namespace pneumarm::sweep {
namespace {

// the shipped experiments' controller: 1.8 ms, 25 Hz acceleration filter, SPVA at 134 kg
control::PvaConfig Controller() {
  control::PvaConfig c;
  c.nominal_mass_kg = 134.0;
  c.differentiator.acceleration_filter = {control::LowPassOrder::kButterworth2, 25.0};
  return c;
}

RobustnessSetup SmallSetup(double delay_s) {
  RobustnessSetup s = DefaultRobustnessSetup(control::PlantModelParams{}, Controller(), delay_s);
  s.masses_kg = {86.5, 134.0, 180.5};
  s.errors = {-0.5, -0.25, 0.0, 0.25, 0.5};
  s.delays_s = {0.0, 0.01, 0.02, 0.03};
  return s;
}

const RobustnessMap& Find(const RobustnessStudy& s, Uncertain p, control::PvaMode mode) {
  for (const RobustnessMap& m : s.maps) {
    if (m.parameter == p && m.controller == mode) return m;
  }
  throw std::logic_error("no such map");
}

TEST(RobustnessStudy, TheDefaultGridHoldsThePapersMasses) {
  const RobustnessSetup s = DefaultRobustnessSetup(control::PlantModelParams{}, Controller(), 0.0);
  for (double mass : {86.5, 134.0, 180.5}) {
    EXPECT_NE(std::find_if(s.masses_kg.begin(), s.masses_kg.end(),
                           [&](double m) { return std::abs(m - mass) < 1e-9; }),
              s.masses_kg.end())
        << mass;
  }
  EXPECT_DOUBLE_EQ(s.errors.front(), -0.5);
  EXPECT_DOUBLE_EQ(s.errors.back(), 0.5);
}

TEST(RobustnessStudy, SpvaAndPpvaAgreeAtTheDesignMassAndTheSpvaIgnoresTheMassEstimate) {
  const RobustnessStudy study = RunRobustnessStudy(SmallSetup(0.0));
  ASSERT_EQ(study.maps.size(), 10u);
  const RobustnessMap& spva = Find(study, Uncertain::kMass, control::PvaMode::kFixed);
  const RobustnessMap& ppva = Find(study, Uncertain::kMass, control::PvaMode::kScheduled);
  // at 134 kg with an exact estimate both have the same gains, so the same poles
  EXPECT_DOUBLE_EQ(spva.spectral_radius[2][1], ppva.spectral_radius[2][1]);
  EXPECT_DOUBLE_EQ(spva.damping[2][1], ppva.damping[2][1]);
  // the SPVA has no mass estimate: its map is the same along the error axis
  for (std::size_t iy = 0; iy < spva.y.size(); ++iy) {
    for (std::size_t ix = 0; ix < spva.masses_kg.size(); ++ix) {
      EXPECT_EQ(spva.damping[iy][ix], spva.damping[2][ix]);
    }
  }
  // the PPVA with exact estimates places the same continuous poles at every mass: the
  // sampled loop's damping stays within a few hundredths of the design's 0.5
  for (std::size_t ix = 0; ix < 3; ++ix) EXPECT_NEAR(ppva.damping[2][ix], 0.52, 0.03) << ix;
  // an SPVA on a heavier plant than its design is less damped (gains too low)
  EXPECT_LT(spva.damping[2][2], spva.damping[2][1] - 0.01);
}

TEST(RobustnessStudy, TheBoundaryIsWhereTheSpectralRadiusIsOne) {
  RobustnessSetup s = SmallSetup(0.0);
  s.masses_kg = {86.5};
  s.delays_s = {0.0, 0.005, 0.01, 0.015, 0.02, 0.025, 0.03};
  const RobustnessStudy study = RunRobustnessStudy(s);
  const RobustnessMap& spva = Find(study, Uncertain::kLoopDelay, control::PvaMode::kFixed);
  // the SPVA at 86.5 kg (gains designed for 134) turns unstable inside 0-30 ms
  ASSERT_TRUE(std::isfinite(spva.boundary_above[0]));
  EXPECT_TRUE(std::isnan(spva.boundary_below[0]));  // nothing below a zero delay
  control::FrozenLoop loop;
  loop.plant = control::Eq5(s.truth, 86.5);
  loop.gains = control::GainsFromModel(control::Eq5(s.truth, 134.0),
                                       control::DesignCoefficients(s.controller.poles));
  loop.acceleration_filter = s.controller.differentiator.acceleration_filter;
  loop.delay_s = spva.boundary_above[0];
  // linear between grid points 5 ms apart: the radius there is 1 to a few 1e-4
  EXPECT_NEAR(control::LoopPoles(loop).spectral_radius, 1.0, 1e-3);
  loop.delay_s = spva.boundary_above[0] - 2e-3;
  EXPECT_LT(control::LoopPoles(loop).spectral_radius, 1.0);
  loop.delay_s = spva.boundary_above[0] + 2e-3;
  EXPECT_GT(control::LoopPoles(loop).spectral_radius, 1.0);
}

TEST(RobustnessStudy, JsonAndFiguresCarryEveryMap) {
  const RobustnessStudy study = RunRobustnessStudy(SmallSetup(0.0056));
  const nlohmann::ordered_json j = RobustnessJson(study);
  EXPECT_EQ(j["maps"].size(), 10u);
  EXPECT_EQ(j["maps"][0]["spectral_radius"].size(), 5u);     // errors
  EXPECT_EQ(j["maps"][0]["spectral_radius"][0].size(), 3u);  // masses
  EXPECT_EQ(j["maps"][8]["parameter"], "loop_delay");
  EXPECT_DOUBLE_EQ(j["maps"][8]["nominal_y"].get<double>(), 0.0056);
  EXPECT_EQ(j["configured"].size(), 2u);
  const auto dir = testing::FreshTempDir("robustness_figures");
  const auto files = WriteRobustnessFigures(dir, study);
  ASSERT_EQ(files.size(), 5u);
  for (const auto& f : files) EXPECT_EQ(testing::ReadText(f).substr(1, 3), "PNG") << f;
}

TEST(RobustnessStudy, RefusesAnEmptyGridOrABadController) {
  RobustnessSetup s = SmallSetup(0.0);
  s.masses_kg.clear();
  EXPECT_THROW(RunRobustnessStudy(s), InputError);
  s = SmallSetup(0.0);
  s.controller.nominal_mass_kg = -1.0;
  EXPECT_THROW(RunRobustnessStudy(s), InputError);
}

}  // namespace
}  // namespace pneumarm::sweep
