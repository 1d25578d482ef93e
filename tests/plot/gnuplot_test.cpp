#include "pneumarm/plot/gnuplot.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdlib>
#include <fstream>

#include <sys/wait.h>
#include <unistd.h>

#include <csignal>
#include <cerrno>

#include "../support/child_process.hpp"
#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/interruption.hpp"

namespace pneumarm::plot {
namespace {

namespace fs = std::filesystem;
constexpr double kPi = 3.14159265358979323846;

// one figure of two panels of 60 s sampled at 1.8 ms (decimated as the toolkit's
// callers decimate): a sine against a dashed reference, and a cosine
std::vector<Figure> SineFigures() {
  std::vector<double> t, sine, cosine;
  for (int k = 0; k < 33334; ++k) {
    t.push_back(k * 1.8e-3);
    sine.push_back(std::sin(2.0 * kPi * 0.7 * t.back()));
    cosine.push_back(std::cos(2.0 * kPi * 0.7 * t.back()));
  }
  Curve reference{"reference", kStyleReference, {}};
  Curve first{"sin", kStyleBlue, {}};
  Curve second{"cos", kStyleRed, {}};
  for (std::size_t i : MinMaxDecimation(sine, kMaxPointsPerCurve)) {
    reference.points.emplace_back(t[i], 0.9 * sine[i]);
    first.points.emplace_back(t[i], sine[i]);
  }
  for (std::size_t i : MinMaxDecimation(cosine, kMaxPointsPerCurve)) {
    second.points.emplace_back(t[i], cosine[i]);
  }
  Figure figure{"sine.png", "two panels", true, 2, 1, 1200, 900, {}};
  figure.panels.push_back({"(a) sine", "v [-]", {reference, first}, 0.0});
  figure.panels.push_back({"(b) cosine", "v [-]", {second}, 1.2});
  return {figure};
}

using pneumarm::testing::ExpectPng;
using pneumarm::testing::Listing;

// sets PATH for one scope
class ScopedPath {
 public:
  explicit ScopedPath(const std::string& value) : old_(std::getenv("PATH")) {
    ::setenv("PATH", value.c_str(), 1);
  }
  ~ScopedPath() { ::setenv("PATH", old_.c_str(), 1); }

 private:
  std::string old_;
};

TEST(Gnuplot, FiguresWithDataAreDrawnAndRenamedIntoPlace) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_figures");
  std::vector<Figure> figures = SineFigures();
  figures.push_back({"empty.png", "no curve", true, 1, 1, 400, 300, {{"none", "v", {}, 0.0}}});
  const std::vector<fs::path> written = DrawFigures(dir, figures);
  ASSERT_EQ(written, std::vector<fs::path>{dir / "sine.png"});
  ExpectPng(written[0]);
  EXPECT_EQ(Listing(dir), std::vector<std::string>{"sine.png"});  // no temporary left
  EXPECT_FALSE(figures[1].HasData());
  EXPECT_TRUE(DrawFigures(dir, {figures[1]}).empty());
  fs::remove_all(dir);
}

// a stop signal while gnuplot draws: gnuplot (in its own process group) is killed and
// reaped, nothing is left in the folder, and the signal comes out as Interrupted
TEST(Gnuplot, AStopSignalEndsGnuplotAndLeavesNothing) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_interrupted");
  const config::InterruptionScope scope;
  ASSERT_EQ(std::raise(SIGTERM), 0);  // received before gnuplot could finish
  try {
    DrawFigures(dir, SineFigures());
    FAIL() << "a stop signal must end the plotting";
  } catch (const config::Interrupted& e) {
    EXPECT_EQ(e.exit_code(), 143);
  }
  EXPECT_TRUE(Listing(dir).empty());
  EXPECT_TRUE(pneumarm::testing::ChildrenOf(::getpid()).empty());
  errno = 0;
  EXPECT_EQ(::waitpid(-1, nullptr, WNOHANG), -1);  // no child, not even an unreaped one
  EXPECT_EQ(errno, ECHILD);
  fs::remove_all(dir);
}

TEST(Gnuplot, SignalFigureOfPanelsAndCurves) {
  const std::filesystem::path png = std::filesystem::path(::testing::TempDir()) / "signals.png";
  std::filesystem::remove(png);
  std::vector<double> t, a, b;
  for (int k = 0; k < 500; ++k) {
    t.push_back(k * 0.01);
    a.push_back(std::sin(k * 0.05));
    b.push_back(std::cos(k * 0.05));
  }
  WriteSignalFigure(png, "two panels", {{"(a) both", "v [-]", {{"sin", t, a}, {"cos", t, b}}},
                                        {"(b) one", "v [-]", {{"sin", t, a}}}});
  ASSERT_TRUE(std::filesystem::exists(png));
  EXPECT_GT(std::filesystem::file_size(png), 10000u);
  // curves whose times and values differ in length, or nothing to draw, are refused
  EXPECT_THROW(WriteSignalFigure(png, "bad", {{"p", "v", {{"c", t, {1.0, 2.0}}}}}),
               InputError);
  EXPECT_THROW(WriteSignalFigure(png, "empty", {{"p", "v", {}}}), InputError);
}

TEST(Gnuplot, MissingGnuplotIsAClearError) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_no_gnuplot");
  const fs::path empty_bin = pneumarm::testing::FreshTempDir("pneumarm_plots_empty_bin");
  {
    const ScopedPath path(empty_bin.string());
    try {
      DrawFigures(dir, SineFigures());
      ADD_FAILURE() << "no error without gnuplot";
    } catch (const InputError& e) {
      EXPECT_NE(std::string(e.what()).find("gnuplot not found"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("gnuplot-nox"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(Listing(dir).empty());
  fs::remove_all(dir);
  fs::remove_all(empty_bin);
}

// a gnuplot that fails: its status and messages reach the error, no image is left
TEST(Gnuplot, FailingGnuplotIsReported) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_failing");
  const fs::path bin = pneumarm::testing::FreshTempDir("pneumarm_plots_failing_bin");
  {
    std::ofstream script(bin / "gnuplot");
    script << "#!/bin/sh\necho 'broken plotter' >&2\nexit 3\n";
  }
  fs::permissions(bin / "gnuplot", fs::perms::owner_all);
  {
    const ScopedPath path(bin.string());
    try {
      DrawFigures(dir, SineFigures());
      ADD_FAILURE() << "no error from a failing gnuplot";
    } catch (const std::runtime_error& e) {
      EXPECT_NE(std::string(e.what()).find("exited with status 3"), std::string::npos) << e.what();
      EXPECT_NE(std::string(e.what()).find("broken plotter"), std::string::npos) << e.what();
    }
  }
  EXPECT_TRUE(Listing(dir).empty());
  fs::remove_all(dir);
  fs::remove_all(bin);
}

// a caller's script: its data and outputs by relative names, only the listed outputs
// moved into place, the temporary folder gone; a missing output is an error
TEST(Gnuplot, GnuplotJobRunsACallersScript) {
  const fs::path dir = pneumarm::testing::FreshTempDir("pneumarm_plots_job");
  const std::string script = GnuplotPngTerminal(400, 300) +
                             "set output 'a.png'\nplot 'line.dat' using 1:2 with lines\nset output\n";
  const std::vector<fs::path> written =
      RunGnuplotJob(dir, script, {{"line.dat", "0 0\n1 1\n2 4\n"}}, {"a.png"});
  ASSERT_EQ(written.size(), 1u);
  EXPECT_EQ(written[0], dir / "a.png");
  std::ifstream png(dir / "a.png", std::ios::binary);
  char magic[4] = {};
  png.read(magic, 4);
  EXPECT_EQ(std::string(magic + 1, 3), "PNG");
  EXPECT_EQ(Listing(dir).size(), 1u);  // the image only: data and script removed
  EXPECT_THROW(RunGnuplotJob(dir, script, {{"line.dat", "0 0\n1 1\n"}}, {"a.png", "b.png"}),
               std::runtime_error);
  fs::remove_all(dir);
}

// decimation keeps every bucket's extremes: a signal flipping sign every sample
// keeps its full envelope, and the global extremes always survive
TEST(Gnuplot, MinMaxDecimationKeepsTheEnvelope) {
  std::vector<double> flipping(100000);
  for (std::size_t i = 0; i < flipping.size(); ++i) flipping[i] = i % 2 ? 2.0 : -2.0;
  flipping[54321] = 7.0;
  flipping[77777] = std::nan("");
  const auto kept = MinMaxDecimation(flipping, 1000);
  ASSERT_LE(kept.size(), 1000u);
  EXPECT_EQ(kept.size(), 1000u);
  EXPECT_TRUE(std::is_sorted(kept.begin(), kept.end()));
  EXPECT_NE(std::find(kept.begin(), kept.end(), 54321u), kept.end());
  int highs = 0;
  int lows = 0;
  for (std::size_t i : kept) {
    ASSERT_TRUE(std::isfinite(flipping[i]));
    (flipping[i] > 0.0 ? highs : lows)++;
  }
  EXPECT_EQ(highs, 500);
  EXPECT_EQ(lows, 500);
  // short signals pass whole, minus their non-finite samples
  EXPECT_EQ(MinMaxDecimation({1.0, std::nan(""), 3.0}, 10), (std::vector<std::size_t>{0, 2}));
  EXPECT_THROW(MinMaxDecimation({1.0}, 1), InputError);
}

}  // namespace
}  // namespace pneumarm::plot
