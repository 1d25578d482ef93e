#include "python_controller.hpp"

#include <cmath>
#include <limits>
#include <string>

namespace pneumarm::python {

namespace {
constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
}  // namespace

PythonController::PythonController(py::object controller, double period_s)
    : controller_(std::move(controller)), period_s_(period_s) {
  if (!py::hasattr(controller_, "reset") || !PyCallable_Check(controller_.ptr())) {
    throw py::type_error(
        "a controller is an object with reset(cycle) and __call__(sample) -> volts, got " +
        py::repr(controller_).cast<std::string>());
  }
  last_gains_ = py::getattr(controller_, "last_gains", py::none());
  auto view = std::make_unique<SampleView>();
  sample_ = view.get();
  sample_object_ = py::cast(std::move(view));
}

PythonController::~PythonController() {
  const py::gil_scoped_acquire gil;
  if (cycle_) cycle_->Close();
  if (sample_) sample_->Point(nullptr);
  cycle_object_ = py::object();
  sample_object_ = py::object();
  last_gains_ = py::object();
  controller_ = py::object();
  error_.reset();
}

void PythonController::KeepError() noexcept {
  if (!error_) error_.emplace();
  PyErr_Clear();
}

void PythonController::Reset(const control::ControlCycle& cycle) noexcept {
  const py::gil_scoped_acquire gil;
  gains_ = {};
  try {
    if (cycle_) cycle_->Close();
    cycle_ = std::make_shared<CycleView>(cycle, period_s_);
    cycle_object_ = py::cast(cycle_);
    controller_.attr("reset")(cycle_object_);
  } catch (py::error_already_set& e) {
    if (!error_) error_.emplace(std::move(e));
  } catch (const std::exception& e) {
    PyErr_SetString(PyExc_RuntimeError, e.what());
    KeepError();
  }
}

double PythonController::Command(const control::Sample& sample) noexcept {
  if (error_) return kNaN;
  const py::gil_scoped_acquire gil;
  sample_->Point(&sample);
  PyObject* result = PyObject_CallOneArg(controller_.ptr(), sample_object_.ptr());
  sample_->Point(nullptr);
  if (!result) {
    KeepError();
    return kNaN;
  }
  const double u_v = PyFloat_AsDouble(result);
  Py_DECREF(result);
  if (u_v == -1.0 && PyErr_Occurred()) {
    KeepError();
    return kNaN;
  }
  if (!last_gains_.is_none()) {
    PyObject* gains = PyObject_CallNoArgs(last_gains_.ptr());
    double g[3] = {kNaN, kNaN, kNaN};
    bool ok = gains && PySequence_Check(gains) && PySequence_Size(gains) == 3;
    for (Py_ssize_t i = 0; ok && i < 3; ++i) {
      PyObject* item = PySequence_GetItem(gains, i);
      g[i] = item ? PyFloat_AsDouble(item) : -1.0;
      Py_XDECREF(item);
      ok = !(g[i] == -1.0 && PyErr_Occurred());
    }
    Py_XDECREF(gains);
    if (!ok) {
      if (!PyErr_Occurred()) {
        PyErr_SetString(PyExc_TypeError,
                        "a controller's last_gains() returns three numbers (kp, kv, ka)");
      }
      KeepError();
      return kNaN;
    }
    gains_ = {g[0], g[1], g[2]};
  }
  return u_v;
}

void PythonController::RethrowIfFailed() {
  if (!error_) return;
  py::error_already_set e = std::move(*error_);
  error_.reset();
  throw e;
}

}  // namespace pneumarm::python
