// pneumarm.InputError and the translation of the library's exceptions: bad input (an
// InputError, a diverging simulation, MuJoCo refusing a model mid-run) is an InputError
// with the message the command line prints after "pneumarm: error: "; a stop signal
// during a call is KeyboardInterrupt, as Ctrl-C anywhere else in Python.

#include <pybind11/pybind11.h>

#include "bindings.hpp"
#include "pneumarm/config/interruption.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/mujoco_messages.hpp"

namespace pneumarm::python {

void BindErrors(py::module_& m) {
  // never destroyed: the exception type lives as long as the interpreter
  static auto& input_error = *new py::exception<InputError>(m, "InputError", PyExc_ValueError);
  input_error.doc() =
      "Bad input: a malformed or out-of-range experiment, a missing file, an unknown name, a "
      "value out of its range. The message names the file, the key and what was expected, "
      "as the command line's.";
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const config::Interrupted& e) {
      PyErr_SetString(PyExc_KeyboardInterrupt, e.what());
    } catch (const InputError& e) {
      input_error(e.what());
    } catch (const sim::MujocoError& e) {
      input_error(e.what());
    }
  });
}

}  // namespace pneumarm::python
