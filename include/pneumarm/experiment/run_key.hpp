#pragma once
// Names one run of the paper's experiment grid: a mass case and a controller, as
// ExperimentSpec::mass_case and ControllerName() spell them.

#include <string>
#include <vector>

namespace pneumarm::experiment {

// (mass case, controller), e.g. {"86.5", "spva"}; ordered for use as a map key
struct RunKey {
  std::string mass_case;   // "86.5", "134", "180.5", "variable" (or free text)
  std::string controller;  // "spva", "ppva", "ppva_mujoco", ...

  bool operator<(const RunKey& other) const;
  bool operator==(const RunKey& other) const;
};

// the four mass cases of the paper: "86.5", "134", "180.5", "variable"
const std::vector<std::string>& PaperMassCases();

// the eight runs of Table 3 in the paper's row order (variable, 86.5, 134, 180.5;
// PPVA before SPVA in each)
const std::vector<RunKey>& PaperRunKeys();

// true for one of the eight runs of Table 3
bool IsPaperRun(const RunKey& key);

// the controller as printed in tables: upper case, e.g. "SPVA"
std::string ControllerLabel(const std::string& controller);

// human-readable, e.g. "86.5 kg, SPVA" or "variable mass, PPVA"
std::string Describe(const RunKey& key);

}  // namespace pneumarm::experiment
