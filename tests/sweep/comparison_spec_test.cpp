// A comparison as sweeps: every controller's sweep samples the rig sweep's Latin
// hypercube (the same cases, case by case), carries the same columns with its own
// controller's values, and resolves as a run; a bad comparison is refused naming the
// key before anything runs.

#include "pneumarm/sweep/comparison_spec.hpp"

#include <gtest/gtest.h>

#include <fstream>
#include <string>
#include <vector>

#include "../support/files.hpp"
#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

namespace fs = std::filesystem;

const fs::path kSource = PNEUMARM_SOURCE_DIR;

// a comparison file in a fresh folder over the shipped nominal variable-mass rigs
fs::path Comparison(const std::string& name, const std::string& body) {
  const fs::path dir = pneumarm::testing::FreshTempDir("comparison_spec_" + name);
  std::ofstream(dir / (name + ".yaml"))
      << "rigs: " << (kSource / "config/sweeps/variable_ppva_uncertainty_lhs.yaml").string()
      << "\n" << body;
  return dir / (name + ".yaml");
}

// the message of the InputError `load` throws ("" when none)
std::string Refusal(const fs::path& file) {
  try {
    LoadComparison(file);
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

TEST(ComparisonSpec, EveryControllerRunsTheRigSweepsCases) {
  const fs::path file = Comparison(
      "same_rigs", "controllers:\n  - {type: ppva}\n  - {type: pid}\n"
                   "  - {type: cascade, cascade: {coulomb_friction_n: 25}}\n");
  const ComparisonSpec c = LoadComparison(file);
  EXPECT_EQ(c.name, "same_rigs");
  ASSERT_EQ(c.controllers.size(), 3u);
  EXPECT_EQ(c.cases, c.rigs.cases.size());  // no `cases`: the rig sweep's 1000
  EXPECT_EQ(c.controller_columns,
            (std::vector<std::string>{"controller.type", "controller.cascade.coulomb_friction_n"}));
  const std::vector<fs::path> files = WriteControllerSweeps(file.parent_path() / "out", c);
  const std::size_t np = c.rigs.parameters.size();
  for (std::size_t k = 0; k < files.size(); ++k) {
    const SweepSpec s = LoadSweep(files[k]);
    EXPECT_EQ(s.name, "same_rigs_" + c.controllers[k].label);
    ASSERT_EQ(s.cases.size(), c.rigs.cases.size());
    ASSERT_EQ(s.parameters.size(), np + 2);
    for (std::size_t i = 0; i < s.cases.size(); ++i) {
      // the rig's values as the rig sweep samples them, then the law's
      EXPECT_EQ(std::vector<std::string>(s.cases[i].begin(), s.cases[i].begin() + np),
                c.rigs.cases[i])
          << c.controllers[k].label << " case " << i;
      EXPECT_EQ(s.cases[i][np], c.controllers[k].label);
    }
    // pid and ppva at the default, no compensation; the cascade at its own
    EXPECT_EQ(s.cases[0][np + 1], k == 2 ? "25" : "0");
    // a case resolves to its law
    EXPECT_EQ(BuildCase(s, 7).spec.controller, k == 0   ? control::ControllerKind::kPpva
                                               : k == 1 ? control::ControllerKind::kPid
                                                        : control::ControllerKind::kCascade);
  }
  // another case count is another sample of the same ranges, the same for every law
  const ComparisonSpec fewer =
      LoadComparison(Comparison("fewer", "cases: 20\ncontrollers: [{type: spva}, {type: ppva}]\n"));
  EXPECT_EQ(fewer.cases, 20u);
  const std::vector<fs::path> few = WriteControllerSweeps(file.parent_path() / "few", fewer);
  const SweepSpec a = LoadSweep(few[0]), b = LoadSweep(few[1]);
  ASSERT_EQ(a.cases.size(), 20u);
  for (std::size_t i = 0; i < 20; ++i) {
    EXPECT_EQ(std::vector<std::string>(a.cases[i].begin(), a.cases[i].begin() + np),
              std::vector<std::string>(b.cases[i].begin(), b.cases[i].begin() + np));
  }
}

TEST(ComparisonSpec, TheShippedComparisonsLoad) {
  for (const char* name : {"variable_uncertainty.yaml", "rig_variable_uncertainty.yaml"}) {
    const ComparisonSpec c = LoadComparison(kSource / "config/comparisons" / name);
    EXPECT_EQ(c.controllers.size(), 6u) << name;
    EXPECT_EQ(c.cases, 200u) << name;
  }
}

TEST(ComparisonSpec, ABadComparisonIsRefusedNamingTheKey) {
  const std::vector<std::pair<std::string, std::string>> cases = {
      {"controllers: [{type: ppva}, {type: ppva}]\n", "controllers[1].type: ppva is listed twice"},
      {"controllers: [{type: open_loop}]\n", "controllers[0].type: open_loop"},
      {"controllers: [{nominal_mass_kg: 100}]\n", "controllers[0].type"},
      {"controllers: [{type: pid, pid: {natural_frequency_rad_s: 1}}]\n",
       "controllers[0] (pid) on the rigs' base"},
      {"controllers: [{type: ppva, dead_zone: {estimate_v: 0.2}}]\n",
       "controllers[0] sets controller.dead_zone.estimate_v, which the rigs"},
      {"controllers: [{type: ppva, cascade: {coulomb_friction_n: 5}}]\n", "controllers[0]"},
      {"controllers: []\n", "controllers: expected a list"},
      {"trace_case: 1000\ncontrollers: [{type: ppva}]\n", "trace_case: 1000"},
      {"cases: -1\ncontrollers: [{type: ppva}]\n", "cases"},
      {"colour: red\ncontrollers: [{type: ppva}]\n", "colour"},
  };
  for (const auto& [body, expected] : cases) {
    const std::string why = Refusal(Comparison("bad", body));
    EXPECT_NE(why.find(expected), std::string::npos) << body << "\n" << why;
  }
  const std::string none = Refusal(Comparison("none", ""));
  EXPECT_NE(none.find("controllers: missing required key"), std::string::npos) << none;
  // a grid is no sample of rigs
  const fs::path dir = pneumarm::testing::FreshTempDir("comparison_spec_grid");
  std::ofstream(dir / "grid.yaml") << "rigs: " << (kSource / "config/sweeps/smoke.yaml").string()
                                   << "\ncontrollers: [{type: ppva}]\n";
  EXPECT_NE(Refusal(dir / "grid.yaml").find("is a grid"), std::string::npos);
}

}  // namespace
}  // namespace pneumarm::sweep
