#pragma once
// The paper's figures 4-9 from our runs, and one run's figure, drawn as PNG through
// the gnuplot driver (plot/gnuplot.hpp). Positions and errors in mm, valve commands in
// V, masses in kg, time in s.

#include <filesystem>
#include <map>
#include <string>
#include <vector>

#include "pneumarm/experiment/run_key.hpp"
#include "pneumarm/io/hw/run_log.hpp"

namespace pneumarm::experiment {

// the logs of several runs by (mass case, controller)
using RunSet = std::map<RunKey, std::vector<io::LogRow>>;

// writes into `dir` (created if needed) those of these figures whose runs are in
// `runs` (a curve whose run is missing is left out, a figure with no curve at all is
// not drawn), and returns the files written:
//   fig4_tracking_86.5kg.png    y_d and y of SPVA and PPVA at 86.5 kg
//   fig5_control_86.5kg.png     u of SPVA (a) and PPVA (b) at 86.5 kg
//   fig6_equivalent_mass.png    variable case: m_E by Steiner (eq. 3) and by MuJoCo
//   fig7_tracking_variable.png  variable case: positions (a) and errors e (b)
//   fig8_control_variable.png   variable case: u of SPVA (a) and PPVA (b)
//   fig9_tracking_errors.png    e of both controllers, (a) 86.5 (b) 134 (c) 180.5 kg
//                               (d) variable
// Throws as plot::DrawFigures.
std::vector<std::filesystem::path> WritePaperFigures(const std::filesystem::path& dir,
                                                     const RunSet& runs);

// one run on one page, written to `file` (a .png): positions, error, valve command
// and equivalent masses over time, under `title`; throws InputError for an empty log,
// and as plot::DrawFigures
void WriteRunFigure(const std::filesystem::path& file, const std::vector<io::LogRow>& rows,
                    const std::string& title);

}  // namespace pneumarm::experiment
