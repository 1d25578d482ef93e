#pragma once
// `pneumarm reproduce --video`: the variable-mass PPVA run of a reproduction rendered
// to variable_ppva.mp4 in its output folder (overview camera, 640x480, 30 fps), as a
// further output of experiment::Reproduce.

#include <filesystem>
#include <string>

#include "pneumarm/experiment/reproduction.hpp"

namespace pneumarm::render {

// the video of the variable-mass PPVA run of the experiments in `experiments_dir`:
// its check refuses a variable_ppva.yaml that holds another run, and the camera and
// encoder settings, before any run (InputError naming `option`, the flag or argument
// that asked for it); its write renders the run's log into <dir>/variable_ppva.mp4
experiment::ReproductionOutput ReproductionVideo(const std::filesystem::path& experiments_dir,
                                                 const std::string& option = "--video");

}  // namespace pneumarm::render
