#include "pneumarm/experiment/plots.hpp"

#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <fstream>
#include <random>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/control/table2.hpp"

namespace pneumarm::experiment {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// a 60 s run at 1.8 ms on Table 2's joint 1: an error proportional to the reference
// velocity, a valve command with (seeded) chattering, a slowly varying mass
std::vector<io::LogRow> SyntheticRun(double chatter_v, unsigned seed) {
  const auto ref = control::Table2Joint1();
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> noise(-1.0, 1.0);
  std::vector<io::LogRow> rows;
  for (int k = 0; k < 33334; ++k) {
    io::LogRow r;
    r.t_s = k * 1.8e-3;
    const auto point = ref.Sample(r.t_s);
    r.y_d_m = point.position;
    r.e_m = 0.08 * point.velocity + 0.3e-3 * std::sin(2.0 * kPi * 0.7 * r.t_s);
    r.y_m = r.y_d_m - r.e_m;
    r.u_v = 40.0 * point.velocity + chatter_v * noise(rng);
    r.me_steiner_kg = 134.0 + 46.0 * std::sin(2.0 * kPi * r.t_s / 60.0);
    r.me_external_kg = r.me_steiner_kg + 1.5;
    rows.push_back(r);
  }
  return rows;
}

using pneumarm::testing::ExpectPng;
using pneumarm::testing::Listing;

TEST(Plots, PaperFiguresFromEightRuns) {
  RunSet runs;
  unsigned seed = 1;
  for (const RunKey& key : PaperRunKeys()) {
    runs[key] = SyntheticRun(key.controller == "spva" ? 1.5 : 0.2, seed++);
  }
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_paper");
  const auto start = std::chrono::steady_clock::now();
  const auto written = WritePaperFigures(dir, runs);
  const double elapsed_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  const std::vector<std::string> expected = {
      "fig4_tracking_86.5kg.png",   "fig5_control_86.5kg.png",  "fig6_equivalent_mass.png",
      "fig7_tracking_variable.png", "fig8_control_variable.png", "fig9_tracking_errors.png"};
  ASSERT_EQ(written.size(), expected.size());
  for (std::size_t i = 0; i < expected.size(); ++i) {
    EXPECT_EQ(written[i], dir / expected[i]);
    ExpectPng(written[i]);
  }
  EXPECT_EQ(Listing(dir), expected);
  // all six figures of eight 60 s runs in a few seconds
  EXPECT_LT(elapsed_s, 10.0);
  fs::remove_all(dir);
}

// a figure with none of its runs is not drawn; one with some of them is
TEST(Plots, MissingRunsLeaveTheirFiguresOut) {
  RunSet runs;
  runs[{"86.5", "spva"}] = SyntheticRun(1.5, 3);
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_partial");
  const auto written = WritePaperFigures(dir, runs);
  EXPECT_EQ(Listing(dir), (std::vector<std::string>{"fig4_tracking_86.5kg.png",
                                                    "fig5_control_86.5kg.png",
                                                    "fig9_tracking_errors.png"}));
  EXPECT_EQ(written.size(), 3u);
  EXPECT_TRUE(WritePaperFigures(pneumarm::testing::FreshTempDir("pneumarm_plots_none"), {}).empty());
  fs::remove_all(dir);
}

TEST(Plots, RunFigureWithAnAwkwardTitle) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_run");
  const fs::path file = dir / "run.png";
  WriteRunFigure(file, SyntheticRun(0.5, 4), "it's run_1 {variable} @ 134 kg");
  ExpectPng(file);
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"run.png"});
  EXPECT_THROW(WriteRunFigure(file, {}, "empty"), InputError);
  fs::remove_all(dir);
}

}  // namespace
}  // namespace pneumarm::experiment
