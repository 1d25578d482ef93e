#pragma once
// A comparison of controllers under uncertainty (config/comparisons/*.yaml, `pneumarm
// compare`): the laws to compare, each a `controller:` section read by the experiment's
// declarations (experiment_spec.hpp) over the rig base's own, and the sampled rigs they
// all run on, a sampled sweep file (config/sweeps/*uncertainty_lhs.yaml) whose base
// experiment, parameters, ranges and sampling seed the comparison takes. Every key is
// declared once below; the reader, the key table and the range tests follow from it.

#include <string>

#include "pneumarm/spec/field.hpp"

namespace pneumarm::spec {

// the largest number of sampled rigs a comparison takes (a sweep's own bound)
inline constexpr int kMaxComparisonRigs = 1000000;

// the keys of a comparison file as written
struct ComparisonFile {
  std::string name;   // empty: the file's stem
  std::string rigs;   // the sampled sweep file, relative to the file
  int cases = 0;      // sampled rigs (0: the rig sweep's own `cases`)
  int trace_case = 0; // the rig of the error-trace figure
  RawYaml controllers;  // a list of controller sections
};

template <class V>
void Visit(V& v, ComparisonFile& p) {
  v.Text({"name", "", 0, 0, "", "the comparison's name (absent: the file's stem)",
          Origin::kSetting},
         p.name);
  v.Text({"rigs", "", 0, 0, "",
          "the sampled rigs: a sweep file of design latin_hypercube or monte_carlo "
          "(config/sweeps/*uncertainty_lhs.yaml), relative to the file; its base experiment, "
          "parameters, ranges and sampling seed are every controller's",
          Origin::kSetting, /*required=*/true},
         p.rigs);
  v.Integer({"cases", "", 0, kMaxComparisonRigs, "0 or a sweep's 1 to 1000000 cases",
             "the number of sampled rigs (0: the rig sweep's own `cases`; another number is "
             "another sample of the same ranges)",
             Origin::kSetting},
            p.cases);
  v.Integer({"trace_case", "", 0, kMaxComparisonRigs - 1, "a case index below `cases`",
             "the rig (case index) whose tracking error every law's trace shows (0: the first)",
             Origin::kSetting},
            p.trace_case);
  v.Raw({"controllers", "", 0, 0, "",
         "the laws compared: a list of `controller:` sections (the experiment's controller.* "
         "keys), each read over the rig base's controller; each type at most once, not "
         "open_loop",
         Origin::kSetting, /*required=*/true},
        p.controllers);
}

}  // namespace pneumarm::spec
