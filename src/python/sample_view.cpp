#include "sample_view.hpp"

#include <pybind11/pybind11.h>

#include <cmath>
#include <stdexcept>

#include "bindings.hpp"

namespace pneumarm::python {

const control::Sample& SampleView::get() const {
  if (!sample_) {
    throw std::runtime_error(
        "this Sample was the view of one control period, which is over: keep sample.copy() "
        "or the values you need instead");
  }
  return *sample_;
}

void BindSample(py::module_& m) {
  using control::Sample;
  py::class_<SampleView> c(m, "Sample",
                           "One sample of the plant, as the control cycle sees it (SI units, "
                           "pressures absolute): the same struct the C++ controllers get. A "
                           "controller is called with a read-only view valid during the call.");
  c.def(py::init([](double t_s, double piston_position_m, double pressure_a_pa,
                    double pressure_b_pa, double q3_m, double q4_rad, double external_mass_kg) {
          Sample s;
          s.t_s = t_s;
          s.piston_position_m = piston_position_m;
          s.pressure_a_pa = pressure_a_pa;
          s.pressure_b_pa = pressure_b_pa;
          s.q3_m = q3_m;
          s.q4_rad = q4_rad;
          s.external_mass_kg = external_mass_kg;
          return std::make_unique<SampleView>(s);
        }),
        py::kw_only(), py::arg("t_s") = 0.0, py::arg("piston_position_m") = 0.0,
        py::arg("pressure_a_pa") = 0.0, py::arg("pressure_b_pa") = 0.0, py::arg("q3_m") = 0.0,
        py::arg("q4_rad") = 0.0, py::arg("external_mass_kg") = std::nan(""),
        "A sample of its own, for calling a controller by hand");
  // the fields, read-only, with the units of control/sample.hpp
  const auto field = [&c](const char* name, double Sample::*member, const char* doc) {
    c.def_property_readonly(
        name, [member](const SampleView& v) { return v.get().*member; }, doc);
  };
  field("t_s", &Sample::t_s, "sample time since the run started [s]");
  field("piston_position_m", &Sample::piston_position_m, "joint 1: piston position y [m]");
  field("pressure_a_pa", &Sample::pressure_a_pa, "chamber A pressure, absolute [Pa]");
  field("pressure_b_pa", &Sample::pressure_b_pa, "chamber B pressure, absolute [Pa]");
  field("q3_m", &Sample::q3_m, "joint 3 (radial slide) [m]");
  field("q4_rad", &Sample::q4_rad, "joint 4 (wrist pitch) [rad]");
  field("external_mass_kg", &Sample::external_mass_kg,
        "the simulation's own equivalent mass [kg]; NaN where the plant has none (hardware)");
  c.def("copy", [](const SampleView& v) { return std::make_unique<SampleView>(v.get()); },
        "A Sample of its own with this one's values (a view is valid only during its call)");
  c.def("__repr__", [](const SampleView& v) {
    const Sample& s = v.get();
    return py::str("Sample(t_s={}, piston_position_m={}, pressure_a_pa={}, pressure_b_pa={}, "
                   "q3_m={}, q4_rad={}, external_mass_kg={})")
        .format(s.t_s, s.piston_position_m, s.pressure_a_pa, s.pressure_b_pa, s.q3_m, s.q4_rad,
                s.external_mass_kg);
  });
}

}  // namespace pneumarm::python
