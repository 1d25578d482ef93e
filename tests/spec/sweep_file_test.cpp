// Sweep files through the schema: the file's own keys and its entries' keys declared
// once, every numeric one within its range, a grid's values and a sampled range's ends
// within the range of the key they vary, and a key the design does not read refused.

#include "pneumarm/spec/sweep_file.hpp"

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <string>

#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/field_paths.hpp"

namespace pneumarm::spec {
namespace {

const double kTried[] = {0.0,    -1.0, 1e-300, 1e300, std::numeric_limits<double>::quiet_NaN(),
                         std::numeric_limits<double>::infinity()};

YAML::Node Scalar(double value) {
  if (std::isnan(value)) return YAML::Node(".nan");
  if (std::isinf(value)) return YAML::Node(".inf");
  return YAML::Node(RoundTripNumber(value));
}

bool IsNumeric(const FlatField& f) {
  return f.kind == FieldKind::kNumber || f.kind == FieldKind::kInteger ||
         f.kind == FieldKind::kSeed;
}

// the text of `error`, or "" when `body` throws nothing
template <class F>
std::string ErrorOf(F&& body) {
  try {
    body();
  } catch (const InputError& e) {
    return e.what();
  }
  return "";
}

std::vector<SweepParameter> Parameters(const std::string& text) {
  config::YamlSection root = config::YamlSection::LoadString(text, "sweep.yaml");
  const SweepFile f = ReadSweepFile(root);
  return ReadSweepParameters(f, "sweep.yaml");
}

// the sweep file's own numeric keys, tried with the values no sweep has
TEST(SweepFileRanges, EveryNumericKeyRefusesWhatNoSweepHasNamingItself) {
  int numeric = 0;
  for (const FlatField& f : Flatten(SweepFile{})) {
    if (!IsNumeric(f)) continue;
    ++numeric;
    for (const double value : kTried) {
      SweepFile s;
      const bool inside = value >= f.key.min && value <= f.key.max;
      const std::string error = ErrorOf([&] { SetField(s, f.path, Scalar(value), "sweep.yaml"); });
      if (error.empty()) {
        EXPECT_TRUE(inside) << f.path << " accepted " << value;
      } else {
        EXPECT_FALSE(inside && f.kind == FieldKind::kNumber) << error;
        EXPECT_NE(error.find("sweep.yaml: " + f.path + ": "), std::string::npos) << error;
      }
    }
    EXPECT_LT(f.key.max, 1e300) << f.path;
    EXPECT_GT(std::string(f.key.range_reason).size(), 5u) << f.path << " has no reason";
  }
  EXPECT_EQ(numeric, 2);  // cases, seed; an entry's values are its key's
  for (const FlatField& f : Flatten(SweepParameterEntry{})) EXPECT_FALSE(IsNumeric(f)) << f.path;
}

// every numeric key of an experiment and of a robot profile, as a sweep's grid value and
// as either end of a sampled range, tried with the values no run has: refused naming the
// entry and the key unless the key's own range holds it
TEST(SweepFileRanges, EveryValueAndRangeEndLiesWithinItsKeysRange) {
  const ExperimentFile document;
  const RobotProfile profile;
  int keys = 0;
  const auto check = [&](const FlatField& f, const std::string& path) {
    ++keys;
    for (const double value : kTried) {
      const bool inside = value >= f.key.min && value <= f.key.max;
      // a grid value, read as the one reader reads it
      SweepParameter grid;
      grid.path = path;
      grid.values = {Scalar(value).Scalar()};
      const std::string grid_error =
          ErrorOf([&] { CheckSweepValues(grid, 2, document, profile, "robot.yaml", "sweep.yaml"); });
      if (grid_error.empty()) {
        EXPECT_TRUE(inside) << path << " accepted the grid value " << value;
      } else {
        EXPECT_FALSE(inside && f.kind == FieldKind::kNumber) << grid_error;
        EXPECT_NE(grid_error.find("sweep.yaml: parameters[2]: " + PathInFile(path) + ": "),
                  std::string::npos)
            << grid_error;
      }
      // a range from the tried value to the key's far end (the reader refuses the
      // non-finite ends and an empty range itself: below)
      if (!std::isfinite(value)) continue;
      SweepParameter range;
      range.path = path;
      range.sampled = true;
      range.integer = f.kind != FieldKind::kNumber;
      range.min = value < f.key.max ? value : f.key.min;
      range.max = value < f.key.max ? f.key.max : value;
      const std::string range_error =
          ErrorOf([&] { CheckSweepValues(range, 2, document, profile, "robot.yaml", "sweep.yaml"); });
      if (range_error.empty()) {
        EXPECT_TRUE(inside) << path << " accepted the range end " << value;
      } else {
        EXPECT_FALSE(inside) << range_error;
        EXPECT_NE(range_error.find("sweep.yaml: parameters[2].range: " + RoundTripNumber(value) +
                                   " outside " + path + "'s range"),
                  std::string::npos)
            << range_error;
      }
    }
  };
  for (const FlatField& f : Flatten(ExperimentFile{})) {
    if (IsNumeric(f)) check(f, f.path);
  }
  for (const FlatField& f : Flatten(RobotProfile{})) {
    if (IsNumeric(f)) check(f, "robot." + f.path);
  }
  EXPECT_GT(keys, 60);
  // the case: an LHS factor on a pneumatics key past its physics
  SweepParameter p{"robot.pneumatics.thermodynamics.initial_pressure_pa", {}, 1e-300, 4e5, false,
                   true};
  EXPECT_NE(ErrorOf([&] { CheckSweepValues(p, 0, document, profile, "robot.yaml", "s.yaml"); })
                .find("s.yaml: parameters[0].range: 1e-300 outside "
                      "robot.pneumatics.thermodynamics.initial_pressure_pa's range [50000, 2e+06] "
                      "Pa (absolute;"),
            std::string::npos);
}

TEST(SweepFile, NonFiniteOrEmptyRangesAndNonNumericTargetsAreRefused) {
  const std::string head = "base: b.yaml\ndesign: latin_hypercube\ncases: 4\nparameters:\n";
  for (const char* range : {"[.nan, 1]", "[0, .inf]", "[2, 1]", "[1]"}) {
    const std::string error =
        ErrorOf([&] { Parameters(head + "  - {path: seed, range: " + range + ", integer: true}\n"); });
    EXPECT_NE(error.find("sweep.yaml: parameters[0].range: "), std::string::npos)
        << range << ": " << error;
  }
  const std::vector<SweepParameter> p =
      Parameters(head + "  - {path: controller.type, range: [0, 1]}\n");
  EXPECT_NE(ErrorOf([&] { CheckSweepValues(p[0], 0, ExperimentFile{}, RobotProfile{}, "robot.yaml", "s.yaml"); })
                .find("'controller.type' is not a number"),
            std::string::npos);
  const std::vector<SweepParameter> seed = Parameters(head + "  - {path: seed, range: [1, 9]}\n");
  EXPECT_NE(
      ErrorOf([&] { CheckSweepValues(seed[0], 0, ExperimentFile{}, RobotProfile{}, "robot.yaml", "s.yaml"); })
          .find("parameters[0].integer: 'seed' holds integers"),
      std::string::npos);
}

// each key whose declaration says when it is read, set where it is not: refused naming
// the file and the key
TEST(SweepFileUnusedKeys, EveryConditionalKeySetWhereItIsNotReadIsRefused) {
  int conditional = 0;
  for (const FlatField& f : Flatten(SweepFile{})) {
    if (f.used_when.empty()) continue;
    ++conditional;
    ASSERT_FALSE(f.in_use) << f.path << ": in use in a grid";
    const std::string text = "base: b.yaml\n" + f.path + ": " +
                             std::to_string(static_cast<long>(f.key.max)) +
                             "\nparameters:\n  - {path: seed, value: 3}\n";
    const std::string error = ErrorOf([&] { Parameters(text); });
    EXPECT_NE(error.find("sweep.yaml: " + f.path + ": set to "), std::string::npos) << error;
    EXPECT_NE(error.find(f.used_when), std::string::npos) << error;
  }
  for (const FlatField& f : Flatten(SweepParameterEntry{})) {
    if (f.used_when.empty()) continue;
    ++conditional;
    ASSERT_EQ(f.path, "integer");
    const std::string error = ErrorOf(
        [&] { Parameters("base: b.yaml\nparameters:\n  - {path: seed, values: [1], integer: true}\n"); });
    EXPECT_NE(error.find("sweep.yaml: parameters[0].integer: set to true, but only read when "),
              std::string::npos)
        << error;
  }
  EXPECT_EQ(conditional, 3);
  // where the design reads them they are accepted
  EXPECT_EQ(Parameters("base: b.yaml\ndesign: monte_carlo\ncases: 5\nseed: 9\nparameters:\n"
                       "  - {path: seed, range: [1, 9], integer: true}\n")
                .front()
                .integer,
            true);
}

}  // namespace
}  // namespace pneumarm::spec
