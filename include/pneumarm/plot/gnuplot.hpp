#pragma once
// Line figures drawn by gnuplot (a subprocess found on PATH) as PNG: the data and a
// script go to a temporary folder inside the output folder, gnuplot runs there in a
// process group of its own (a stop signal ends it: config::Interrupted), and each image
// is renamed into place once gnuplot has finished without error. The general driver
// of every plot of the toolkit (the paper's figures, identification fits, a sweep's
// histograms, the robustness maps); it knows no run, log or experiment.

#include <cstddef>
#include <filesystem>
#include <string>
#include <utility>
#include <vector>

namespace pneumarm::plot {

// line styles (gnuplot), one per role of a curve
inline constexpr const char* kStyleReference = "lc rgb 'black' dt 2 lw 1.5";  // a target
inline constexpr const char* kStyleRed = "lc rgb '#d62728' lw 1";
inline constexpr const char* kStyleBlue = "lc rgb '#1f77b4' lw 1";
inline constexpr const char* kStyleBlueBold = "lc rgb '#1f77b4' lw 1.5";
inline constexpr const char* kStyleOrangeDashed = "lc rgb '#ff7f0e' dt 2 lw 1.5";

// one point of a curve: (t [s] or the x value, the value)
using Point = std::pair<double, double>;

// one curve: its key label, its gnuplot style, its points
struct Curve {
  std::string label;
  std::string style;
  std::vector<Point> points;
};

// one panel: its curves share the axes (x labelled t [s])
struct Panel {
  std::string title;
  std::string ylabel;
  std::vector<Curve> curves;
  double y_half_range = 0.0;  // > 0: y from -y_half_range to +y_half_range; else automatic
};

// one PNG of `rows` x `cols` panels (a panel without curves leaves its place empty)
struct Figure {
  std::string file;  // name of the PNG inside the output folder
  std::string title;
  bool title_enhanced = true;  // false for titles from user text (no gnuplot markup)
  int rows = 1;
  int cols = 1;
  int width_px = 1200;
  int height_px = 700;
  std::vector<Panel> panels;

  // whether any panel has a curve
  bool HasData() const;
};

// at most this many points per curve: longer signals are cut into buckets and keep
// each bucket's minimum and maximum, so chattering envelopes survive decimation
inline constexpr std::size_t kMaxPointsPerCurve = 4000;

// the indices of `values` to plot, in order, at most `max_points` (>= 2): all finite
// ones if that few, else per bucket of about 2 n / max_points samples the indices of its
// minimum and maximum (non-finite values are skipped)
std::vector<std::size_t> MinMaxDecimation(const std::vector<double>& values,
                                          std::size_t max_points);

// gnuplot's full path from $PATH; throws InputError naming the Debian package
// (gnuplot-nox) when it is not there
std::filesystem::path FindGnuplot();

// draws those of `figures` that have data into `dir` (created if needed) and returns
// the files written, in order; none with data: nothing is run and nothing returned.
// Throws InputError if gnuplot is missing or `dir` is not writable, std::runtime_error
// with gnuplot's messages if it fails, config::Interrupted on a stop signal.
std::vector<std::filesystem::path> DrawFigures(const std::filesystem::path& dir,
                                               const std::vector<Figure>& figures);

// one signal over time for WriteSignalFigure (t_s and values of the same length)
struct SignalCurve {
  std::string label;
  std::vector<double> t_s;
  std::vector<double> values;
};

// one panel of WriteSignalFigure: its curves share the axes
struct SignalPanel {
  std::string title;
  std::string ylabel;
  std::vector<SignalCurve> curves;
};

// `panels` stacked on one page written to `file` (a .png) under `title`; the first
// curve of a panel is drawn black, the next ones in colour; each curve decimated to
// kMaxPointsPerCurve; throws InputError for curves of unequal lengths or nothing finite
// to draw, and as DrawFigures
void WriteSignalFigure(const std::filesystem::path& file, const std::string& title,
                       const std::vector<SignalPanel>& panels);

// a data file of a GnuplotJob: its name inside the job's folder and its content
struct GnuplotData {
  std::string name;
  std::string text;
};

// a caller's own gnuplot script, run as DrawFigures runs its own: `data` and the script
// go into a temporary folder inside `dir`, gnuplot runs with that folder as its current
// one (the script names the data and its PNG outputs by relative paths; its first line
// sets `cairo` to 1 when the pngcairo terminal exists), and each of `outputs` is renamed
// into `dir` once gnuplot has finished without error; returns the files written and
// throws as DrawFigures (std::runtime_error also when an output is missing)
std::vector<std::filesystem::path> RunGnuplotJob(const std::filesystem::path& dir,
                                                 const std::string& script,
                                                 const std::vector<GnuplotData>& data,
                                                 const std::vector<std::string>& outputs);

// the line selecting a PNG terminal of `width_px` x `height_px` for a GnuplotJob
// (pngcairo when there, else png)
std::string GnuplotPngTerminal(int width_px, int height_px);

}  // namespace pneumarm::plot
