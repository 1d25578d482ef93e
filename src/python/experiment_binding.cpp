// pneumarm.Experiment (an experiment::ExperimentSpec, validated by the library's one
// reader) and load_experiment.

#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <filesystem>

#include "bindings.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"

namespace pneumarm::python {

void BindExperiment(py::module_& m) {
  using experiment::ExperimentSpec;
  py::class_<ExperimentSpec> c(m, "Experiment",
                               "A run described in YAML (config/experiments/*.yaml), loaded and "
                               "validated by the library's reader");
  c.def_readonly("name", &ExperimentSpec::name, "the file's stem unless `name:` is given")
      .def_readonly("file", &ExperimentSpec::file, "where it was read from")
      .def_readonly("mass_case", &ExperimentSpec::mass_case,
                    "\"86.5\", \"134\", \"180.5\", \"variable\" or free text")
      .def_readonly("model_file", &ExperimentSpec::model_file, "MJCF scene")
      .def_readonly("robot_file", &ExperimentSpec::robot_file, "robot profile (YAML)")
      .def_readonly("duration_s", &ExperimentSpec::duration_s, "run length [s]")
      .def_readonly("control_period_s", &ExperimentSpec::control_period_s,
                    "control period [s] (paper: 1.8 ms)")
      .def_readonly("physics_timestep_s", &ExperimentSpec::physics_timestep_s,
                    "physics timestep [s]")
      .def_readonly("seed", &ExperimentSpec::seed, "the sensors' noise seed")
      .def_property_readonly(
          "controller",
          [](const ExperimentSpec& e) { return experiment::ControllerName(e.controller); },
          "spva, ppva, ppva_mujoco or open_loop")
      .def(
          "with_robot",
          [](const ExperimentSpec& e, const std::filesystem::path& robot_file) {
            ExperimentSpec copy = e;
            experiment::ApplyRobotProfile(robot_file, &copy);
            return copy;
          },
          py::arg("robot_file"),
          "A copy run on another robot profile (e.g. config/robot_rig.yaml or one identify "
          "wrote)")
      .def("__repr__", [](const ExperimentSpec& e) {
        return "<pneumarm.Experiment " + e.name + " (" + experiment::ControllerName(e.controller) +
               ", mass case " + e.mass_case + ") from " + e.file.string() + ">";
      });
  m.def(
      "load_experiment",
      [](const std::filesystem::path& path) { return experiment::LoadExperiment(path); },
      py::arg("path"),
      "Reads and validates an experiment file; raises InputError naming the file and key",
      py::call_guard<py::gil_scoped_release>());
}

}  // namespace pneumarm::python
