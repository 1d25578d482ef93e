#include "pneumarm/sweep/sweep_spec.hpp"

#include <yaml-cpp/yaml.h>

#include <cinttypes>
#include <cmath>
#include <cstdio>
#include <fstream>
#include <random>
#include <sstream>
#include <utility>

#include "pneumarm/input_error.hpp"
#include "pneumarm/config/yaml_document.hpp"
#include "pneumarm/config/yaml_section.hpp"

namespace pneumarm::sweep {
namespace {

using config::Range;
using config::YamlSection;

// the prefix of paths into the robot file the experiment names
const std::string kRobotPrefix = "robot.";

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

YAML::Node ParseTree(const std::string& text, const std::string& origin) {
  return config::ParseYaml(text, origin);
}

std::vector<std::string> SplitPath(const std::string& path) {
  std::vector<std::string> parts;
  std::size_t begin = 0;
  while (true) {
    const std::size_t dot = path.find('.', begin);
    parts.push_back(path.substr(begin, dot - begin));
    if (dot == std::string::npos) break;
    begin = dot + 1;
  }
  return parts;
}

// the path inside its file: a robot.* path without the prefix, else the path itself
bool IsRobotPath(const std::string& path) { return path.rfind(kRobotPrefix, 0) == 0; }
std::string PathInFile(const std::string& path) {
  return IsRobotPath(path) ? path.substr(kRobotPrefix.size()) : path;
}

// writes `value` at `path` (relative to `root`), creating the mappings on the way
void SetPath(YAML::Node root, const std::string& path, const std::string& value,
             const std::string& origin) {
  const std::vector<std::string> parts = SplitPath(PathInFile(path));
  // yaml-cpp: `=` between nodes assigns the content, reset() rebinds the handle
  YAML::Node node;
  node.reset(root);
  std::string walked;
  for (std::size_t i = 0; i + 1 < parts.size(); ++i) {
    walked += (walked.empty() ? "" : ".") + parts[i];
    if (!node[parts[i]].IsDefined() || node[parts[i]].IsNull()) {
      node[parts[i]] = YAML::Node(YAML::NodeType::Map);
    } else if (!node[parts[i]].IsMap()) {
      throw InputError(origin + ": " + walked + ": holds a value, not a section, so '" + path +
                       "' cannot be set");
    }
    YAML::Node next = node[parts[i]];
    node.reset(next);
  }
  node[parts.back()] = value;
}

// overrides written into the trees of one case
using Overrides = std::vector<std::pair<std::string, std::string>>;  // path, value

CaseExperiment Build(const SweepSpec& sweep, const Overrides& overrides) {
  YAML::Node experiment = ParseTree(sweep.base_yaml, sweep.base_file.string());
  for (const auto& [path, value] : overrides) {
    if (!IsRobotPath(path)) SetPath(experiment, path, value, sweep.base_file.string());
  }
  std::string robot_dump;
  const experiment::RobotTreeSource robot_source = [&](const std::filesystem::path& robot_file) {
    YAML::Node robot = ParseTree(ReadText(robot_file), robot_file.string());
    for (const auto& [path, value] : overrides) {
      if (IsRobotPath(path)) SetPath(robot, path, value, robot_file.string());
    }
    robot_dump = YAML::Dump(robot["pneumatics"]);
    return robot;
  };
  CaseExperiment c{experiment::LoadExperiment(sweep.base_file, experiment, robot_source), ""};
  char timestep[64];
  std::snprintf(timestep, sizeof timestep, "%a", c.spec.physics_timestep_s);
  // the coupling is written into the model with the pneumatics, from the experiment
  const int coupling = static_cast<int>(c.spec.pneumatics.coupling);
  c.model_key = c.spec.model_file.string() + "\n" + timestep + "\n" + std::to_string(coupling) +
                "\n" + robot_dump;
  return c;
}

// FNV-1a, 64 bits: an identity of the inputs (not a security measure)
std::uint64_t Fnv1a(const std::string& text, std::uint64_t h) {
  for (const unsigned char c : text) {
    h ^= c;
    h *= 0x100000001b3ULL;
  }
  return h;
}

std::string FormatNumber(double value) {
  char text[64];
  std::snprintf(text, sizeof text, "%.9g", value);
  return text;
}

// a uniform number in [0, 1) from 53 bits of the generator (the same on every platform)
double Uniform(std::mt19937_64& rng) { return static_cast<double>(rng() >> 11) * 0x1.0p-53; }

// a value of a sampled parameter at the fraction t in [0, 1) of its range
std::string ValueAt(const Parameter& p, double t) {
  if (!p.sampled) return p.values.front();
  if (p.integer) {
    const double span = p.max - p.min + 1.0;
    return FormatNumber(std::min(p.max, p.min + std::floor(t * span)));
  }
  return FormatNumber(p.min + t * (p.max - p.min));
}

void MakeCases(SweepSpec& s, std::size_t sampled_cases, YamlSection& root) {
  const std::size_t np = s.parameters.size();
  if (s.design == Design::kGrid) {
    std::size_t total = 1;
    for (const Parameter& p : s.parameters) {
      total *= p.values.size();
      if (total > 1000000) root.Fail("parameters", "the grid has more than 1000000 cases");
    }
    for (std::size_t i = 0; i < total; ++i) {
      std::vector<std::string> row(np);
      std::size_t rest = i;
      for (std::size_t j = np; j-- > 0;) {
        const std::vector<std::string>& v = s.parameters[j].values;
        row[j] = v[rest % v.size()];
        rest /= v.size();
      }
      s.cases.push_back(std::move(row));
    }
    return;
  }
  std::mt19937_64 rng(s.sampling_seed);
  const std::size_t n = sampled_cases;
  // Latin hypercube: for each parameter a random order of the n strata (Fisher-Yates)
  std::vector<std::vector<std::size_t>> strata(np, std::vector<std::size_t>(n));
  if (s.design == Design::kLatinHypercube) {
    for (std::size_t j = 0; j < np; ++j) {
      for (std::size_t i = 0; i < n; ++i) strata[j][i] = i;
      for (std::size_t i = n; i-- > 1;) {
        const auto k = static_cast<std::size_t>(Uniform(rng) * static_cast<double>(i + 1));
        std::swap(strata[j][i], strata[j][std::min(k, i)]);
      }
    }
  }
  for (std::size_t i = 0; i < n; ++i) {
    std::vector<std::string> row(np);
    for (std::size_t j = 0; j < np; ++j) {
      const double u = Uniform(rng);
      const double t = s.design == Design::kLatinHypercube
                           ? (static_cast<double>(strata[j][i]) + u) / static_cast<double>(n)
                           : u;
      row[j] = ValueAt(s.parameters[j], t);
    }
    s.cases.push_back(std::move(row));
  }
}

// refuses a path the loaders do not read: set alone to its first value, the base
// must load or fail on something else than an unknown key on the way to the path
void CheckPath(const SweepSpec& s, const Parameter& p, std::size_t j) {
  const std::string where =
      s.file.string() + ": parameters[" + std::to_string(j) + "].path: '" + p.path + "': ";
  try {
    Build(s, {{p.path, s.cases.empty() ? ValueAt(p, 0.0) : s.cases.front()[j]}});
  } catch (const InputError& e) {
    const std::string message = e.what();
    const std::vector<std::string> parts = SplitPath(PathInFile(p.path));
    std::string prefix;
    for (const std::string& part : parts) {
      prefix += (prefix.empty() ? "" : ".") + part;
      if (message.find(": " + prefix + ": unknown key") != std::string::npos) {
        throw InputError(where + "not a parameter the experiment reads (" +
                         (IsRobotPath(p.path) ? "in its robot file: " : "") + message +
                         "; robot parameters start with 'robot.')");
      }
    }
    if (message.find("cannot be set") != std::string::npos) throw InputError(where + message);
  }
}

}  // namespace

const char* DesignName(Design design) {
  switch (design) {
    case Design::kGrid:
      return "grid";
    case Design::kLatinHypercube:
      return "latin_hypercube";
    case Design::kMonteCarlo:
      return "monte_carlo";
  }
  return "unknown";
}

SweepSpec LoadSweep(const std::filesystem::path& file, const std::string& validated_hash) {
  const std::string text = ReadText(file);
  YamlSection root = YamlSection::LoadString(text, file.string());
  SweepSpec s;
  s.file = file;
  s.name = root.String("name", file.stem().string());
  s.base_file = root.ResolvePath("base");
  const std::string design =
      root.Choice("design", {"grid", "latin_hypercube", "monte_carlo"}, "grid");
  s.design = design == "grid"              ? Design::kGrid
             : design == "latin_hypercube" ? Design::kLatinHypercube
                                           : Design::kMonteCarlo;
  std::size_t sampled_cases = 0;
  if (s.design != Design::kGrid) {
    sampled_cases = static_cast<std::size_t>(root.Integer("cases", 0, 1, 1000000));
    if (!root.Has("cases")) root.Fail("cases", "missing required key (a sampled design's N)");
    s.sampling_seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, 1 << 30));
  }
  for (YamlSection& ps : root.List("parameters")) {
    Parameter p;
    p.path = ps.String("path");
    for (const Parameter& q : s.parameters) {
      if (q.path == p.path) ps.Fail("path", "'" + p.path + "' is listed twice");
    }
    const int given = ps.Has("value") + ps.Has("values") + ps.Has("range");
    if (given != 1) ps.Fail("path", "needs exactly one of value, values (grid) or range (sampled)");
    if (ps.Has("value")) {
      p.values = {ps.String("value")};
    } else if (ps.Has("values")) {
      if (s.design != Design::kGrid) ps.Fail("values", "lists belong to design: grid; use range");
      p.values = ps.Strings("values");
    } else {
      if (s.design == Design::kGrid) ps.Fail("range", "ranges belong to sampled designs; use values");
      const std::vector<double> range = ps.Numbers("range", Range::kAny, "");
      if (range.size() != 2 || !(range[1] > range[0])) {
        ps.Fail("range", "expected [min, max] with max > min");
      }
      p.min = range[0];
      p.max = range[1];
      p.sampled = true;
      p.integer = ps.Boolean("integer", false);
      if (p.integer && (p.min != std::floor(p.min) || p.max != std::floor(p.max))) {
        ps.Fail("range", "an integer parameter needs integer bounds");
      }
    }
    for (const std::string& v : p.values) {
      // results.csv holds the values as written, unquoted
      if (v.find_first_of(",\"\n\r") != std::string::npos) {
        ps.Fail(ps.Has("value") ? "value" : "values",
                "'" + v + "': a value may not hold commas, quotes or line breaks");
      }
    }
    ps.Finish();
    s.parameters.push_back(std::move(p));
  }
  if (s.parameters.empty()) root.Fail("parameters", "expected at least one parameter");
  root.Finish();

  s.base_yaml = ReadText(s.base_file);
  experiment::ExperimentSpec base;
  try {
    base = experiment::LoadExperiment(s.base_file);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": base: " + e.what());
  }
  MakeCases(s, sampled_cases, root);

  std::uint64_t h = 0xcbf29ce484222325ULL;
  for (const std::string& part : {text, s.base_yaml, ReadText(base.robot_file)}) {
    h = Fnv1a(part + '\0', h);
  }
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, h);
  s.hash = hex;
  // each check loads the experiment, its MJCF compiled (about 30 ms); what they find
  // depends on the three files' text alone, which the hash covers
  if (s.hash != validated_hash) {
    for (std::size_t j = 0; j < s.parameters.size(); ++j) CheckPath(s, s.parameters[j], j);
    s.paths_checked = true;
  }
  return s;
}

CaseExperiment BuildCase(const SweepSpec& sweep, std::size_t index) {
  Overrides overrides;
  const std::vector<std::string>& values = sweep.cases.at(index);
  for (std::size_t j = 0; j < sweep.parameters.size(); ++j) {
    overrides.emplace_back(sweep.parameters[j].path, values[j]);
  }
  return Build(sweep, overrides);
}

}  // namespace pneumarm::sweep
