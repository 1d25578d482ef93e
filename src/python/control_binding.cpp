// pneumarm.Cycle (the control cycle a controller's reset receives), pneumarm.PvaController
// (the library's SPVA / PPVA as a Python controller: reset(cycle), __call__(sample)), and
// pneumarm.gains (the design at one mass, as `pneumarm gains --json`).

#include <pybind11/complex.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <memory>
#include <stdexcept>

#include "bindings.hpp"
#include "cycle_view.hpp"
#include "pneumarm/control/plant_model.hpp"
#include "pneumarm/control/pole_placement.hpp"
#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/experiment/experiment_spec.hpp"
#include "pneumarm/input_error.hpp"
#include "sample_view.hpp"

namespace pneumarm::python {

const control::ControlCycle& CycleView::get() const {
  if (!cycle_) {
    throw std::runtime_error("the run this control cycle belonged to has ended");
  }
  return *cycle_;
}

namespace {

// the library's PvaController, called with the cycle its reset gave it
class PvaBinding {
 public:
  explicit PvaBinding(const control::PvaConfig& config) : pva_(config) {}

  void Reset(std::shared_ptr<CycleView> cycle) {
    cycle_ = std::move(cycle);
    pva_.Reset();
  }
  // eq. 6 on what the cycle would give its own controller for `sample` [V]
  double Call(const SampleView& sample) {
    if (!cycle_) {
      throw std::runtime_error("PvaController: call reset(cycle) before the first sample");
    }
    return pva_.Step(cycle_->get().InputFor(sample.get()));
  }
  control::PvaController& pva() { return pva_; }

 private:
  control::PvaController pva_;
  std::shared_ptr<CycleView> cycle_;
};

py::dict GainsDict(const control::PvaGains& g) {
  py::dict d;
  d["kp"] = g.kp;
  d["kv"] = g.kv;
  d["ka"] = g.ka;
  return d;
}

py::tuple GainsTuple(const control::FeedbackGains& g) {
  return py::make_tuple(g.kp_v_per_m, g.kv_v_s_per_m, g.ka_v_s2_per_m);
}

}  // namespace

void BindControl(py::module_& m) {
  py::class_<control::ControllerInput>(
      m, "ControllerInput",
      "What a feedback controller is given for one sample: the reference of joint 1 and the "
      "scheduling mass")
      .def_readonly("t_s", &control::ControllerInput::t_s, "time [s]")
      .def_readonly("y_m", &control::ControllerInput::y_m, "measured piston position [m]")
      .def_readonly("y_d_m", &control::ControllerInput::y_d_m, "desired position [m]")
      .def_readonly("dy_d_m_per_s", &control::ControllerInput::dy_d_m_per_s,
                    "desired velocity [m/s]")
      .def_readonly("ddy_d_m_per_s2", &control::ControllerInput::ddy_d_m_per_s2,
                    "desired acceleration [m/s^2]")
      .def_readonly("mass_kg", &control::ControllerInput::mass_kg,
                    "scheduling mass [kg]: Steiner's, or the simulation's for ppva_mujoco");

  py::class_<CycleView, std::shared_ptr<CycleView>>(
      m, "Cycle",
      "The control cycle a controller runs in, given to its reset(cycle): the experiment's "
      "references and Steiner law. Valid until the run ends.")
      .def_property_readonly("period_s", &CycleView::period_s, "control period [s]")
      .def_property_readonly(
          "controller",
          [](const CycleView& c) { return control::ControllerName(c.get().spec().controller); },
          "the experiment's own controller: spva, ppva, ppva_mujoco or open_loop")
      .def_property_readonly(
          "max_command_v", [](const CycleView& c) { return c.get().spec().max_command_v; },
          "the valve's range [V]: commands are held to +-max_command_v")
      .def(
          "reference",
          [](const CycleView& c, double t_s) {
            const control::TrajectoryPoint p = c.get().spec().joint1.Sample(t_s);
            return py::make_tuple(p.position, p.velocity, p.acceleration);
          },
          py::arg("t_s"),
          "joint 1's reference at t_s: (position [m], velocity [m/s], acceleration [m/s^2])")
      .def(
          "steiner_mass_kg",
          [](const CycleView& c, double q3_m, double q4_rad) {
            return c.get().SteinerMass_kg(q3_m, q4_rad);
          },
          py::arg("q3_m"), py::arg("q4_rad"),
          "the Steiner-law equivalent mass m_E [kg] at joint 3 q3_m [m], joint 4 q4_rad [rad]")
      .def(
          "input_for",
          [](const CycleView& c, const SampleView& s) { return c.get().InputFor(s.get()); },
          py::arg("sample"),
          "what the cycle gives a feedback controller for `sample` (a ControllerInput)");

  py::class_<PvaBinding>(
      m, "PvaController",
      "The paper's PVA state feedback (eq. 6) with fixed gains (SPVA) or gains scheduled on "
      "the equivalent mass (PPVA), the library's own: a controller for pneumarm.run, "
      "reset(cycle) then one call per sample, or stepped by hand with step()")
      .def_static(
          "from_experiment",
          [](const experiment::ExperimentSpec& e) {
            if (e.controller == control::ControllerKind::kOpenLoop) {
              throw InputError(e.file.string() +
                               ": controller.type: open_loop has no PVA controller");
            }
            return std::make_unique<PvaBinding>(experiment::CycleSpecOf(e).pva);
          },
          py::arg("experiment"), "The experiment's own SPVA or PPVA, as its run builds it")
      .def("reset", &PvaBinding::Reset, py::arg("cycle"),
           "Forgets the history (differentiator, gains) and takes the cycle whose references "
           "and mass it follows")
      .def("__call__", &PvaBinding::Call, py::arg("sample"),
           "The valve command [V] for one sample, with the cycle's reference and mass")
      .def(
          "step",
          [](PvaBinding& b, double t_s, double y_m, double y_d_m, double dy_d_m_per_s,
             double ddy_d_m_per_s2, double mass_kg) {
            control::ControllerInput in;
            in.t_s = t_s;
            in.y_m = y_m;
            in.y_d_m = y_d_m;
            in.dy_d_m_per_s = dy_d_m_per_s;
            in.ddy_d_m_per_s2 = ddy_d_m_per_s2;
            in.mass_kg = mass_kg;
            return b.pva().Step(in);
          },
          py::kw_only(), py::arg("t_s"), py::arg("y_m"), py::arg("y_d_m"),
          py::arg("dy_d_m_per_s") = 0.0, py::arg("ddy_d_m_per_s2") = 0.0,
          py::arg("mass_kg") = 0.0,
          "Eq. 6 on an input of your own (e.g. another reference) [V]")
      .def(
          "last_gains", [](PvaBinding& b) { return GainsTuple(b.pva().last_gains()); },
          "(kp [V/m], kv [V s/m], ka [V s^2/m]) of the last step, as the log records them")
      .def_property_readonly(
          "mode",
          [](PvaBinding& b) {
            return b.pva().config().mode == control::PvaMode::kFixed ? "spva" : "ppva";
          },
          "spva (gains fixed at nominal_mass_kg) or ppva (scheduled on the mass)")
      .def_property_readonly(
          "nominal_mass_kg", [](PvaBinding& b) { return b.pva().config().nominal_mass_kg; },
          "design mass of the fixed gains [kg]")
      .def_property_readonly(
          "period_s", [](PvaBinding& b) { return b.pva().period_s(); },
          "the period the differentiator expects [s]")
      .def_property_readonly(
          "poles",
          [](PvaBinding& b) {
            const control::Poles& p = b.pva().poles();
            return std::vector<std::complex<double>>(p.begin(), p.end());
          },
          "the desired closed-loop poles [1/s]")
      .def_property_readonly(
          "gains", [](PvaBinding& b) { return GainsDict(b.pva().telemetry().gains); },
          "{kp, kv, ka} of the last step (after reset: the nominal gains)")
      .def_property_readonly(
          "gain_mass_kg", [](PvaBinding& b) { return b.pva().telemetry().gain_mass_kg; },
          "the mass the last step's gains were designed at [kg]")
      .def_property_readonly(
          "velocity_estimate_m_per_s",
          [](PvaBinding& b) { return b.pva().telemetry().estimate.velocity; },
          "the differentiator's velocity at the last step [m/s]")
      .def_property_readonly(
          "acceleration_estimate_m_per_s2",
          [](PvaBinding& b) { return b.pva().telemetry().estimate.acceleration; },
          "the differentiator's acceleration at the last step [m/s^2]")
      .def_property_readonly(
          "u_pva_v", [](PvaBinding& b) { return b.pva().telemetry().u_pva_v; },
          "eq. 6's output before the dead-zone inverse and saturation, last step [V]")
      .def(
          "design_gains",
          [](PvaBinding& b, double mass_kg) {
            const control::PvaConfig& c = b.pva().config();
            return GainsDict(
                control::GainsFromModel(control::Eq5(c.plant, mass_kg), b.pva().desired()));
          },
          py::arg("mass_kg"), "{kp, kv, ka}: eq. 12 at eq. 5's model at mass_kg [kg]");

  m.def(
      "gains",
      [](double mass_kg) {
        const control::PvaDesign d =
            control::DesignAtMass(control::PoleSpec{}, control::PlantModelParams{}, mass_kg);
        py::dict out;
        out["b0"] = d.model.b0;
        out["a1"] = d.model.a1;
        out["a2"] = d.model.a2;
        out["kp"] = d.gains.kp;
        out["kv"] = d.gains.kv;
        out["ka"] = d.gains.ka;
        out["poles"] = std::vector<std::complex<double>>(d.poles.begin(), d.poles.end());
        return out;
      },
      py::arg("mass_kg"),
      "The linear model (eq. 5) and PVA gains (eq. 12) at one equivalent mass, Table 1's "
      "parameters, as `pneumarm gains --mass M --json`: {b0, a1, a2, kp, kv, ka, poles} in SI "
      "units");
}

}  // namespace pneumarm::python
