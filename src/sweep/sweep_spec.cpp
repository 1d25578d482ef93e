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
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/sweep_file.hpp"

namespace pneumarm::sweep {
namespace {

using config::Range;
using config::YamlSection;

std::string ReadText(const std::filesystem::path& file) {
  std::ifstream in(file, std::ios::binary);
  if (!in) throw InputError(file.string() + ": cannot open the file");
  std::stringstream text;
  text << in.rdbuf();
  return text.str();
}

// the key of the compiled model: every key declared as written into the model (the
// schema's changes_model), with the model file as resolved
std::string ModelKey(const experiment::ExperimentSpec& spec) {
  std::string key = spec.model_file.string() + "\n";
  for (const spec::FlatField& f : spec::Flatten(spec.document)) {
    if (f.changes_model && f.path != "model") key += f.path + "=" + f.value + "\n";
  }
  for (const spec::FlatField& f : spec::Flatten(spec.profile)) {
    if (f.changes_model) key += "robot." + f.path + "=" + f.value + "\n";
  }
  return key;
}

// what the checks against the compiled model read: the model, the mass case, the
// trajectories (no sweep varies them), the cylinder's stroke, and the belt with the
// steps that must resolve it
std::string ModelCheckKey(const experiment::ExperimentSpec& spec) {
  std::string key = spec.model_file.string() + "\n" + spec.mass_case + "\n";
  for (const spec::FlatField& f : spec::Flatten(spec.document)) {
    if (f.path == "physics_timestep_s" || f.path == "control_period_s") {
      key += f.path + "=" + f.value + "\n";
    }
  }
  for (const spec::FlatField& f : spec::Flatten(spec.profile)) {
    if (f.path.rfind("pneumatics.cylinder.", 0) == 0 || f.path.rfind("belt.", 0) == 0) {
      key += f.path + "=" + f.value + "\n";
    }
  }
  return key;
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
      if (total > static_cast<std::size_t>(spec::kMaxSweepCases)) {
        root.Fail("parameters", "the grid has more than " + std::to_string(spec::kMaxSweepCases) + " cases");
      }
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
  // Latin hypercube: for each sampled parameter a random order of the n strata
  // (Fisher-Yates). A fixed parameter draws nothing, here or below: adding one leaves the
  // sample as it was (a comparison's controllers are fixed columns over one sample)
  std::vector<std::vector<std::size_t>> strata(np, std::vector<std::size_t>(n));
  if (s.design == Design::kLatinHypercube) {
    for (std::size_t j = 0; j < np; ++j) {
      if (!s.parameters[j].sampled) continue;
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
      if (!s.parameters[j].sampled) {
        row[j] = s.parameters[j].values.front();
        continue;
      }
      const double u = Uniform(rng);
      const double t = s.design == Design::kLatinHypercube
                           ? (static_cast<double>(strata[j][i]) + u) / static_cast<double>(n)
                           : u;
      row[j] = ValueAt(s.parameters[j], t);
    }
    s.cases.push_back(std::move(row));
  }
}

}  // namespace

std::string TextHash(const std::string& text) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016" PRIx64, Fnv1a(text, 0xcbf29ce484222325ULL));
  return hex;
}

std::string CaseSpecHash(const experiment::ExperimentSpec& spec) {
  std::string text = spec.model_file.string() + "\n" + spec.robot_file.string() + "\n";
  for (const spec::FlatField& f : spec::Flatten(spec.document)) {
    text += f.path + "=" + f.value + "\n";
  }
  for (const spec::FlatField& f : spec::Flatten(spec.profile)) {
    text += "robot." + f.path + "=" + f.value + "\n";
  }
  // the structured parts (Flatten lists them without a value), a plugin's parameters too
  for (const spec::RawYaml* raw : {&spec.document.trajectories, &spec.document.controller.schedule,
                                   &spec.document.controller.params}) {
    if (raw->node.IsDefined()) text += YAML::Dump(raw->node) + "\n";
  }
  return TextHash(text);
}

bool NumericPath(const std::string& path) {
  const std::vector<spec::FlatField> experiment_fields = spec::Flatten(spec::ExperimentFile{});
  const std::vector<spec::FlatField> robot_fields = spec::Flatten(spec::RobotProfile{});
  // a plugin's parameters are numbers (control/plugin_abi.h)
  if (experiment::IsPluginParameter(path)) return true;
  const spec::FlatField* f = spec::SweepTarget(path, experiment_fields, robot_fields);
  return f != nullptr && (f->kind == spec::FieldKind::kNumber ||
                          f->kind == spec::FieldKind::kInteger ||
                          f->kind == spec::FieldKind::kSeed);
}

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

SweepSpec LoadSweep(const std::filesystem::path& file, const std::string& validated_hash,
                    const spec::KeyValues& set) {
  const std::string text = ReadText(file);
  YamlSection root = YamlSection::LoadString(text, file.string());
  const spec::SweepFile f = spec::ReadSweepFile(root, set);
  SweepSpec s;
  s.file = file;
  s.set = set;
  s.name = f.name.empty() ? file.stem().string() : f.name;
  s.base_file = std::filesystem::path(f.base);
  if (s.base_file.is_relative()) s.base_file = root.Directory() / s.base_file;
  s.base_file = s.base_file.lexically_normal();
  s.design = f.design;
  const std::size_t sampled_cases = s.design == Design::kGrid ? 0 : static_cast<std::size_t>(f.cases);
  s.sampling_seed = f.seed;
  s.parameters = spec::ReadSweepParameters(f, file.string());

  try {
    s.base = experiment::ReadExperimentSpec(s.base_file);
  } catch (const InputError& e) {
    throw InputError(file.string() + ": base: " + e.what());
  }
  // every value against its key's declaration before any case is made
  for (std::size_t j = 0; j < s.parameters.size(); ++j) {
    const spec::SweepParameter& p = s.parameters[j];
    if (!experiment::IsPluginParameter(p.path)) {
      spec::CheckSweepValues(p, j, s.base.document, s.base.profile, s.base.robot_file.string(),
                             file.string());
      continue;
    }
    // a plugin's parameter, declared by its library: each value, or a range's two ends
    // (the declared range is an interval), set on the base as a case will set it
    const std::string where = file.string() + ": parameters[" + std::to_string(j) + "]";
    std::vector<std::string> values = p.values;
    if (p.sampled) values = {spec::RoundTripNumber(p.min), spec::RoundTripNumber(p.max)};
    for (const std::string& v : values) {
      experiment::WithValues(s.base, {{{p.path, YAML::Node(v)}}, where});
    }
  }
  MakeCases(s, sampled_cases, root);

  // the keys set over the file, as its text would hold them
  std::string set_text;
  for (const spec::KeyValue& kv : set.values) set_text += kv.path + "=" + YAML::Dump(kv.value) + "\n";
  s.hash = TextHash(text + '\0' + ReadText(s.base_file) + '\0' + ReadText(s.base.robot_file) +
                    '\0' + (set_text.empty() ? "" : set_text + '\0'));
  // the base against its compiled model (about 30 ms); what it finds depends on the
  // files' text alone, which the hash covers (a job array's tasks skip it)
  if (s.hash != validated_hash) {
    try {
      experiment::CheckAgainstModel(s.base);
    } catch (const InputError& e) {
      throw InputError(file.string() + ": base: " + e.what());
    }
    s.base_model_checked = true;
  }
  return s;
}

CaseExperiment BuildCase(const SweepSpec& sweep, std::size_t index) {
  const std::vector<std::string>& values = sweep.cases.at(index);
  experiment::KeyValues set{{}, sweep.file.string()};
  for (std::size_t j = 0; j < sweep.parameters.size(); ++j) {
    set.values.push_back({sweep.parameters[j].path, YAML::Node(values[j])});
  }
  CaseExperiment c{experiment::WithValues(sweep.base, set), ""};
  if (ModelCheckKey(c.spec) != ModelCheckKey(sweep.base)) experiment::CheckAgainstModel(c.spec);
  c.model_key = ModelKey(c.spec);
  return c;
}

}  // namespace pneumarm::sweep
