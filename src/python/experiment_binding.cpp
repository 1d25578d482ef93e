// pneumarm.Experiment (a run resolved from its document and robot profile by the
// schema, spec/experiment_spec.hpp) and load_experiment. The fields are the schema's
// declarations, visited (spec::Flatten), not a list of keys here: e.duration_s,
// e.controller.nominal_mass_kg, e.robot.pneumatics.valve.dead_zone_fraction, each set
// through the one reader's checks (spec::SetField: range, unit, the key named in the
// InputError) and the run resolved again; save() writes the document by the one writer.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cstdlib>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/control/plugin_library.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/spec/field_paths.hpp"
#include "pneumarm/spec/robot_profile.hpp"
#include "pneumarm/spec/yaml_writer.hpp"

namespace pneumarm::python {
namespace {

namespace fs = std::filesystem;
using experiment::ExperimentSpec;

// which struct a path is in: the experiment file's keys or its robot profile's
enum class Part { kExperiment, kRobot };

std::vector<spec::FlatField> Fields(const ExperimentSpec& e, Part part) {
  return part == Part::kExperiment ? spec::Flatten(e.document) : spec::Flatten(e.profile);
}

// a section of an experiment's keys under `prefix` ("controller.", "pneumatics.valve.")
struct SectionView {
  py::object owner;  // the pneumarm.Experiment
  Part part;
  std::string prefix;
};

const char* PartName(Part part) { return part == Part::kExperiment ? "experiment" : "robot"; }

// the value of a declared key as Python sees it
py::object ValueOf(const spec::FlatField& f) {
  switch (f.kind) {
    case spec::FieldKind::kNumber:
      if (f.value.empty()) return py::none();
      return py::float_(std::strtod(f.value.c_str(), nullptr));
    case spec::FieldKind::kInteger:
    case spec::FieldKind::kSeed:
      return py::int_(py::str(f.value));
    case spec::FieldKind::kChoice:
    case spec::FieldKind::kText:
      return py::str(f.value);
    case spec::FieldKind::kRaw:
      break;
  }
  throw py::attribute_error(f.path + ": a structured part (trajectories, schedule): set it in "
                            "the YAML file");
}

// a plugin controller's parameters (controller.params.<name>): declared by its library,
// not by the schema, so read off the library's table; `params` (the section) is only a
// plugin's
bool IsPluginSection(Part part, const std::string& path) {
  return part == Part::kExperiment && path + "." == experiment::kPluginParameters;
}

// the loaded library of a plugin controller; throws AttributeError naming `path` for
// another law
std::shared_ptr<const control::PluginLibrary> PluginOf(const ExperimentSpec& e,
                                                        const std::string& path) {
  if (e.controller != control::ControllerKind::kPlugin) {
    throw py::attribute_error(path + ": only a plugin controller has parameters (controller.type "
                              "is " + experiment::ControllerName(e.controller) + ")");
  }
  std::shared_ptr<const control::PluginLibrary> library;
  CallLibrary([&] { library = control::PluginLibrary::Open(e.plugin.library); });
  return library;
}

// the names the plugin declares, for a message
std::string DeclaredNames(const pneumarm_plugin_table& t) {
  std::string names;
  for (std::size_t i = 0; i < t.param_count; ++i) {
    names += std::string(i == 0 ? "" : ", ") + t.params[i].name;
  }
  return names;
}

// the index of the parameter `name` in the plugin's table; throws `Error` (AttributeError
// for a read, InputError for a set) naming the path and what the plugin declares
template <typename Error>
std::size_t PluginParameterIndex(const pneumarm_plugin_table& t, const std::string& name,
                                 const std::string& origin) {
  for (std::size_t i = 0; i < t.param_count; ++i) {
    if (name == t.params[i].name) return i;
  }
  throw Error(origin + std::string(experiment::kPluginParameters) + name + ": plugin '" +
              t.name + "' declares no such parameter (it declares: " + DeclaredNames(t) + ")");
}

// a plugin parameter's value as the run has it (the file's, or the declared default)
py::object PluginParameter(const ExperimentSpec& e, const std::string& path) {
  const std::shared_ptr<const control::PluginLibrary> library = PluginOf(e, path);
  const pneumarm_plugin_table& t = library->table();
  const std::size_t i = PluginParameterIndex<py::attribute_error>(
      t, path.substr(std::string(experiment::kPluginParameters).size()), "");
  return py::float_(i < e.plugin.params.size() ? e.plugin.params[i] : t.params[i].default_value);
}

// the key at `path`, or the section view under it
py::object Get(py::object owner, Part part, const std::string& path) {
  const ExperimentSpec& e = owner.cast<const ExperimentSpec&>();
  if (IsPluginSection(part, path)) {
    PluginOf(e, path);
    return py::cast(SectionView{owner, part, path + "."});
  }
  if (part == Part::kExperiment && experiment::IsPluginParameter(path)) {
    return PluginParameter(e, path);
  }
  const std::vector<spec::FlatField> fields = Fields(e, part);
  for (const spec::FlatField& f : fields) {
    if (f.path == path) return ValueOf(f);
  }
  for (const spec::FlatField& f : fields) {
    if (f.path.compare(0, path.size() + 1, path + ".") == 0) {
      return py::cast(SectionView{owner, part, path + "."});
    }
  }
  throw py::attribute_error(std::string("'") + path + "' is not a key of the " + PartName(part) +
                            " schema (docs/keys.md lists them)");
}

// the YAML scalar of a Python value: numbers at full precision
YAML::Node Scalar(py::handle value) {
  if (py::isinstance<py::bool_>(value)) return YAML::Node(value.cast<bool>() ? "true" : "false");
  if (py::isinstance<py::int_>(value)) return YAML::Node(py::str(value).cast<std::string>());
  if (py::isinstance<py::float_>(value)) {
    return YAML::Node(spec::RoundTripNumber(value.cast<double>()));
  }
  return YAML::Node(py::str(value).cast<std::string>());
}

// sets the key at `path` by the path of `--set` and of a sweep's case
// (experiment::WithValues: the reader's checks, a key that follows another while absent
// following it) and resolves the run again (its checks against the model included); the
// experiment is unchanged if refused
void Set(ExperimentSpec& e, Part part, const std::string& path, py::handle value) {
  if (part == Part::kExperiment && experiment::IsPluginParameter(path)) {
    // a name the plugin does not declare: one message naming the file and the path
    const std::shared_ptr<const control::PluginLibrary> library = PluginOf(e, path);
    CallLibrary([&] {
      PluginParameterIndex<InputError>(
          library->table(), path.substr(std::string(experiment::kPluginParameters).size()),
          e.file.string() + ": ");
    });
  }
  const experiment::KeyValues set{
      {{part == Part::kExperiment ? path : "robot." + path, Scalar(value)}}, e.file.string()};
  CallLibrary([&] {
    ExperimentSpec resolved = experiment::WithValues(e, set);
    experiment::CheckAgainstModel(resolved);
    e = std::move(resolved);
  });
}

py::dict KeyInfo(const spec::FlatField& f) {
  py::dict d;
  d["path"] = f.path;
  d["unit"] = f.key.unit;
  if (f.kind == spec::FieldKind::kNumber || f.kind == spec::FieldKind::kInteger) {
    d["min"] = f.key.min;
    d["max"] = f.key.max;
    d["range_reason"] = f.key.range_reason;
  }
  if (f.kind == spec::FieldKind::kChoice) d["choices"] = f.choices;
  d["doc"] = f.key.doc;
  d["origin"] = spec::OriginName(f.key.origin);
  d["value"] = f.kind == spec::FieldKind::kRaw ? py::object(py::none()) : ValueOf(f);
  return d;
}

// the declared keys of a part under `prefix`, with their declarations
py::list Keys(const ExperimentSpec& e, Part part, const std::string& prefix) {
  py::list out;
  if (part == Part::kExperiment && prefix == experiment::kPluginParameters) {
    // the plugin's declarations, as its reader checks them
    const std::shared_ptr<const control::PluginLibrary> library = PluginOf(e, "controller.params");
    const pneumarm_plugin_table& t = library->table();
    for (std::size_t i = 0; i < t.param_count; ++i) {
      const pneumarm_plugin_param& d = t.params[i];
      py::dict k;
      k["path"] = prefix + d.name;
      k["unit"] = std::string(d.unit);
      k["min"] = d.min;
      k["max"] = d.max;
      k["range_reason"] = std::string("the range plugin '") + t.name + "' declares";
      k["doc"] = std::string(d.doc);
      k["origin"] = spec::OriginName(spec::Origin::kSetting);
      k["value"] = PluginParameter(e, prefix + d.name);
      out.append(k);
    }
    return out;
  }
  for (const spec::FlatField& f : Fields(e, part)) {
    if (f.path.compare(0, prefix.size(), prefix) == 0) out.append(KeyInfo(f));
  }
  return out;
}

// the top-level names under `prefix`, for dir()
py::list Names(const ExperimentSpec& e, Part part, const std::string& prefix) {
  py::list out;
  if (part == Part::kExperiment && prefix == experiment::kPluginParameters) {
    const std::shared_ptr<const control::PluginLibrary> library = PluginOf(e, "controller.params");
    for (std::size_t i = 0; i < library->table().param_count; ++i) {
      out.append(library->table().params[i].name);
    }
    return out;
  }
  std::string last;
  for (const spec::FlatField& f : Fields(e, part)) {
    if (f.path.compare(0, prefix.size(), prefix) != 0) continue;
    const std::string rest = f.path.substr(prefix.size());
    const std::string name = rest.substr(0, rest.find('.'));
    if (name != last) out.append(name);
    last = name;
  }
  return out;
}

// a path in the document relative to the file's folder, absolute for a copy elsewhere
std::string Rebased(const std::string& path, const fs::path& from, const fs::path& to) {
  if (path.empty() || fs::path(path).is_absolute()) return path;
  if (fs::absolute(from.parent_path()) == fs::absolute(to.parent_path())) return path;
  return (fs::absolute(from.parent_path()) / path).lexically_normal().string();
}

}  // namespace

void BindExperiment(py::module_& m) {
  py::class_<SectionView>(m, "Keys",
                          "A section of an experiment's (or its robot profile's) keys, as "
                          "attributes with the schema's names")
      .def("__getattr__",
           [](const SectionView& s, const std::string& name) {
             return Get(s.owner, s.part, s.prefix + name);
           })
      .def("__setattr__",
           [](const SectionView& s, const std::string& name, py::handle value) {
             Set(s.owner.cast<ExperimentSpec&>(), s.part, s.prefix + name, value);
           })
      .def("__dir__",
           [](const SectionView& s) {
             return Names(s.owner.cast<const ExperimentSpec&>(), s.part, s.prefix);
           })
      .def(
          "keys",
          [](const SectionView& s) {
            return Keys(s.owner.cast<const ExperimentSpec&>(), s.part, s.prefix);
          },
          "The keys of this section: path, unit, range and its reason, doc, origin, value")
      .def("__repr__", [](const SectionView& s) {
        return "<pneumarm.Keys " + std::string(PartName(s.part)) + " " + s.prefix + ">";
      });

  py::class_<ExperimentSpec> c(m, "Experiment",
                               "A run described in YAML (config/experiments/*.yaml), loaded and "
                               "validated by the schema's reader. Its keys are attributes with "
                               "the schema's names (docs/keys.md): e.duration_s, "
                               "e.controller.nominal_mass_kg, and e.robot.<profile key>; "
                               "setting one checks it as the reader does (InputError naming "
                               "the key) and resolves the run again.");
  c.def_readonly("name", &ExperimentSpec::name, "the file's stem unless `name:` is given")
      .def_readonly("file", &ExperimentSpec::file, "where it was read from")
      .def_readonly("model_file", &ExperimentSpec::model_file, "the MJCF scene, resolved")
      .def_readonly("robot_file", &ExperimentSpec::robot_file, "the robot profile, resolved")
      .def_property_readonly(
          "robot",
          [](py::object self) { return SectionView{self, Part::kRobot, ""}; },
          "the robot profile's keys (e.robot.pneumatics.valve.dead_zone_fraction, ...)")
      .def("__getattr__",
           [](py::object self, const std::string& name) {
             return Get(self, Part::kExperiment, name);
           })
      .def("__setattr__",
           [](py::object self, const std::string& name, py::handle value) {
             ExperimentSpec& e = self.cast<ExperimentSpec&>();
             // e.robot = path: the run on that profile (the file's `robot` key follows)
             if (name == "robot") {
               const fs::path robot_file = py::str(value).cast<std::string>();
               CallLibrary([&] { experiment::ApplyRobotProfile(robot_file, &e); });
               e.document.robot = fs::absolute(robot_file).lexically_normal().string();
               return;
             }
             Set(e, Part::kExperiment, name, value);
           })
      .def("__dir__",
           [](const ExperimentSpec& e) {
             py::list names = Names(e, Part::kExperiment, "");
             for (const char* n : {"file", "model_file", "robot_file", "robot", "keys",
                                   "with_robot", "save"}) {
               names.append(n);
             }
             return names;
           })
      .def(
          "keys", [](const ExperimentSpec& e) { return Keys(e, Part::kExperiment, ""); },
          "The experiment file's keys: path, unit, range and its reason, doc, origin, value")
      .def(
          "with_robot",
          [](const ExperimentSpec& e, const fs::path& robot_file) {
            ExperimentSpec copy = e;
            CallLibrary([&] { experiment::ApplyRobotProfile(robot_file, &copy); });
            return copy;
          },
          py::arg("robot_file"),
          "A copy run on another robot profile (e.g. config/robot_rig.yaml or one identify "
          "wrote)")
      .def(
          "save",
          [](const ExperimentSpec& e, const fs::path& path, std::optional<fs::path> robot_path) {
            CallLibrary([&] {
              spec::ExperimentFile document = e.document;
              document.model = Rebased(document.model, e.file, path);
              if (robot_path) {
                config::WriteFileAtomically(
                    *robot_path,
                    spec::WriteRobotProfile(e.profile, {"Robot profile written by pneumarm "
                                                        "(Python), from " +
                                                        e.robot_file.string()}));
                document.robot = fs::absolute(*robot_path).lexically_normal().string();
              } else {
                document.robot = Rebased(document.robot, e.file, path);
              }
              config::WriteFileAtomically(
                  path, spec::WriteYaml(document, {"Experiment written by pneumarm (Python), "
                                                   "from " + e.file.string()}));
            });
          },
          py::arg("path"), py::arg("robot_path") = py::none(),
          "Writes the experiment's keys by the one writer (relative paths kept valid); with "
          "robot_path, its robot profile too (edits of e.robot are kept only so), named by the "
          "written experiment")
      .def("__repr__", [](const ExperimentSpec& e) {
        return "<pneumarm.Experiment " + e.name + " (" + experiment::ControllerName(e.controller) +
               ", mass case " + e.mass_case + ") from " + e.file.string() + ">";
      });
  m.def(
      "load_experiment",
      [](const fs::path& path) { return experiment::LoadExperiment(path); }, py::arg("path"),
      "Reads and validates an experiment file; raises InputError naming the file and key",
      py::call_guard<py::gil_scoped_release>());
}

}  // namespace pneumarm::python
