#include "pneumarm/experiment/plots.hpp"

#include <algorithm>
#include <cmath>
#include <utility>

#include "pneumarm/input_error.hpp"
#include "pneumarm/plot/gnuplot.hpp"

namespace pneumarm::experiment {
namespace {

namespace fs = std::filesystem;

constexpr double kMmPerM = 1000.0;

// line styles, one per role
const char* const kStyleDesired = plot::kStyleReference;
const char* const kStyleSpva = plot::kStyleRed;
const char* const kStylePpva = plot::kStyleBlue;
const char* const kStyleSteiner = plot::kStyleBlueBold;
const char* const kStyleMujoco = plot::kStyleOrangeDashed;

using plot::Curve;
using plot::Figure;
using plot::Panel;
using plot::Point;
using Accessor = double (*)(const io::LogRow&);

double DesiredMm(const io::LogRow& r) { return r.y_d_m * kMmPerM; }
double PositionMm(const io::LogRow& r) { return r.y_m * kMmPerM; }
double ErrorMm(const io::LogRow& r) { return r.e_m * kMmPerM; }
double ValveV(const io::LogRow& r) { return r.u_v; }
double SteinerKg(const io::LogRow& r) { return r.me_steiner_kg; }
double MujocoKg(const io::LogRow& r) { return r.me_external_kg; }

// the finite samples of one signal over `rows`, decimated for plotting
std::vector<Point> Decimate(const std::vector<io::LogRow>& rows, Accessor value) {
  std::vector<double> values(rows.size());
  for (std::size_t i = 0; i < rows.size(); ++i) values[i] = value(rows[i]);
  std::vector<Point> out;
  for (std::size_t i : plot::MinMaxDecimation(values, plot::kMaxPointsPerCurve)) {
    out.emplace_back(rows[i].t_s, values[i]);
  }
  return out;
}

const std::vector<io::LogRow>* Find(const RunSet& runs, const std::string& mass_case,
                                const std::string& controller) {
  const auto it = runs.find({mass_case, controller});
  return it == runs.end() ? nullptr : &it->second;
}

// adds the curve of `value` over `rows` unless the run is missing or has no finite value
void AddCurve(Panel& panel, const std::vector<io::LogRow>* rows, Accessor value,
              const std::string& label, const char* style) {
  if (!rows) return;
  Curve curve{label, style, Decimate(*rows, value)};
  if (!curve.points.empty()) panel.curves.push_back(std::move(curve));
}

// y_d (from whichever run is there) and y of both controllers
Panel TrackingPanel(const RunSet& runs, const std::string& mass_case, const std::string& title) {
  Panel p{title, "y [mm]", {}, 0.0};
  const auto* spva = Find(runs, mass_case, "spva");
  const auto* ppva = Find(runs, mass_case, "ppva");
  AddCurve(p, spva ? spva : ppva, DesiredMm, "y_d (desired)", kStyleDesired);
  AddCurve(p, spva, PositionMm, "y, SPVA", kStyleSpva);
  AddCurve(p, ppva, PositionMm, "y, PPVA", kStylePpva);
  return p;
}

Panel ErrorPanel(const RunSet& runs, const std::string& mass_case, const std::string& title) {
  Panel p{title, "e = y_d - y [mm]", {}, 0.0};
  AddCurve(p, Find(runs, mass_case, "spva"), ErrorMm, "SPVA", kStyleSpva);
  AddCurve(p, Find(runs, mass_case, "ppva"), ErrorMm, "PPVA", kStylePpva);
  return p;
}

// one panel per controller, on the same symmetric range so their severity compares
Figure ControlFigure(const RunSet& runs, const std::string& mass_case, const std::string& file,
                     const std::string& title) {
  Figure f{file, title, true, 2, 1, 1200, 900, {}};
  Panel spva{"(a) SPVA (fixed gains)", "u [V]", {}, 0.0};
  Panel ppva{"(b) PPVA (parameterized gains)", "u [V]", {}, 0.0};
  AddCurve(spva, Find(runs, mass_case, "spva"), ValveV, "u, SPVA", kStyleSpva);
  AddCurve(ppva, Find(runs, mass_case, "ppva"), ValveV, "u, PPVA", kStylePpva);
  double max_abs_v = 0.0;
  for (const Panel* p : {&spva, &ppva}) {
    for (const Curve& c : p->curves) {
      for (const Point& pt : c.points) max_abs_v = std::max(max_abs_v, std::abs(pt.second));
    }
  }
  const double half_range = std::max(0.1, 1.05 * max_abs_v);
  spva.y_half_range = ppva.y_half_range = half_range;
  f.panels = {std::move(spva), std::move(ppva)};
  return f;
}

std::vector<Figure> PaperFigures(const RunSet& runs) {
  std::vector<Figure> figures;
  figures.push_back({"fig4_tracking_86.5kg.png", "Fig. 4 - Position tracking, 86.5 kg", true, 1,
                     1, 1200, 700,
                     {TrackingPanel(runs, "86.5", "minimum equivalent mass (86.5 kg)")}});
  figures.push_back(ControlFigure(runs, "86.5", "fig5_control_86.5kg.png",
                                  "Fig. 5 - Control signals, 86.5 kg"));

  const auto* variable = Find(runs, "variable", "ppva");
  const std::string mass_run = variable ? "PPVA run" : "SPVA run";
  if (!variable) variable = Find(runs, "variable", "spva");
  Panel mass{"joints 3 and 4 on their Table 2 trajectories (" + mass_run + ")", "m_E [kg]", {}, 0.0};
  AddCurve(mass, variable, SteinerKg, "Steiner law (eq. 3), measured q_3, q_4", kStyleSteiner);
  AddCurve(mass, variable, MujocoKg, "MuJoCo M[0,0] / R_p^2", kStyleMujoco);
  figures.push_back({"fig6_equivalent_mass.png", "Fig. 6 - Equivalent mass, variable case", true,
                     1, 1, 1200, 700, {std::move(mass)}});

  figures.push_back({"fig7_tracking_variable.png", "Fig. 7 - Position tracking, variable mass",
                     true, 2, 1, 1200, 900,
                     {TrackingPanel(runs, "variable", "(a) position"),
                      ErrorPanel(runs, "variable", "(b) tracking error")}});
  figures.push_back(ControlFigure(runs, "variable", "fig8_control_variable.png",
                                  "Fig. 8 - Control signals, variable mass"));
  figures.push_back({"fig9_tracking_errors.png", "Fig. 9 - Tracking errors", true, 2, 2, 1400, 1000,
                     {ErrorPanel(runs, "86.5", "(a) minimum mass, 86.5 kg"),
                      ErrorPanel(runs, "134", "(b) nominal mass, 134 kg"),
                      ErrorPanel(runs, "180.5", "(c) maximum mass, 180.5 kg"),
                      ErrorPanel(runs, "variable", "(d) variable mass")}});
  return figures;
}

}  // namespace

std::vector<fs::path> WritePaperFigures(const fs::path& dir, const RunSet& runs) {
  return plot::DrawFigures(dir, PaperFigures(runs));
}

void WriteRunFigure(const fs::path& file, const std::vector<io::LogRow>& rows,
                    const std::string& title) {
  if (rows.empty()) throw InputError(file.string() + ": the run log is empty, nothing to plot");
  Panel position{"(a) position", "y [mm]", {}, 0.0};
  AddCurve(position, &rows, DesiredMm, "y_d (desired)", kStyleDesired);
  AddCurve(position, &rows, PositionMm, "y (measured)", kStylePpva);
  Panel error{"(b) tracking error", "e = y_d - y [mm]", {}, 0.0};
  AddCurve(error, &rows, ErrorMm, "e", kStyleSpva);
  Panel valve{"(c) valve command", "u [V]", {}, 0.0};
  AddCurve(valve, &rows, ValveV, "u", kStylePpva);
  Panel mass{"(d) equivalent mass", "m_E [kg]", {}, 0.0};
  AddCurve(mass, &rows, SteinerKg, "Steiner law (eq. 3)", kStyleSteiner);
  AddCurve(mass, &rows, MujocoKg, "MuJoCo M[0,0] / R_p^2", kStyleMujoco);
  const fs::path dir = file.parent_path().empty() ? fs::path(".") : file.parent_path();
  const Figure figure{file.filename().string(), title, false, 4, 1, 1200, 1500,
                      {std::move(position), std::move(error), std::move(valve), std::move(mass)}};
  plot::DrawFigures(dir, {figure});
}

}  // namespace pneumarm::experiment
