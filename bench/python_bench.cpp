// A 60 s experiment (mass_134_spva, the paper's 134 kg SPVA run) through the Python
// package's pneumarm.run, in the same iteration with its C++ controller and with two
// controllers written in Python, in alternation so that the shared machine's load
// drifts cancel in the ratios:
//  - "delegating": a Python object whose __call__ returns pneumarm.PvaController's
//    command (the same law, so the difference is the cost of calling Python once per
//    period: the GIL, the call, the Sample view, the command and the gains back);
//  - "pure_python": the PVA law itself in Python (eq. 6 with backward differences and
//    the SPVA's gains, no numpy), what a user's own law costs.
// The interpreter is embedded, and the package imported from <build>/python, exactly
// as a user's script would import it. Counters: the three runs' thread CPU times, the
// ratios Python / C++ (target: within 3x) and the extra CPU time per control period in
// microseconds.

#include <benchmark/benchmark.h>
#include <pybind11/embed.h>

#include <ctime>
#include <string>

namespace py = pybind11;

namespace {

// this thread's CPU time [s] (the runs and the Python calls are all on it)
double ThreadCpu_s() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) + 1e-9 * static_cast<double>(t.tv_nsec);
}

const char* kControllers = R"(
import pneumarm

class Delegating:
    def __init__(self, experiment):
        self.pva = pneumarm.PvaController.from_experiment(experiment)
    def reset(self, cycle):
        self.pva.reset(cycle)
    def __call__(self, sample):
        return self.pva(sample)
    def last_gains(self):
        return self.pva.last_gains()

class PurePython:
    """u = kp e + kv (dy_d - v) + ka (ddy_d - a), v and a by backward differences, the
    SPVA's gains at its design mass, held to the valve's range."""
    def __init__(self, experiment):
        pva = pneumarm.PvaController.from_experiment(experiment)
        g = pva.design_gains(pva.nominal_mass_kg)
        self.kp, self.kv, self.ka = g["kp"], g["kv"], g["ka"]
    def reset(self, cycle):
        self.cycle = cycle
        self.dt = cycle.period_s
        self.limit = cycle.max_command_v
        self.y1 = self.v1 = None
    def __call__(self, sample):
        y = sample.piston_position_m
        y_d, dy_d, ddy_d = self.cycle.reference(sample.t_s)
        v = 0.0 if self.y1 is None else (y - self.y1) / self.dt
        a = 0.0 if self.v1 is None else (v - self.v1) / self.dt
        self.y1, self.v1 = y, v
        u = self.kp * (y_d - y) + self.kv * (dy_d - v) + self.ka * (ddy_d - a)
        return max(-self.limit, min(self.limit, u))
)";

void BM_PythonController(benchmark::State& state) {
  py::module_::import("sys").attr("path").attr("insert")(0, PNEUMARM_BINARY_DIR "/python");
  py::dict scope;
  py::exec(kControllers, scope);
  py::module_ pneumarm = py::module_::import("pneumarm");
  const py::object experiment = pneumarm.attr("load_experiment")(
      PNEUMARM_SOURCE_DIR "/config/experiments/mass_134_spva.yaml");
  const py::object run = pneumarm.attr("run");
  const py::object delegating = scope["Delegating"](experiment);
  const py::object pure = scope["PurePython"](experiment);
  // one run of each first: the first run of a process pays for its page faults
  run(experiment);
  run(experiment, delegating);
  run(experiment, pure);
  double cpp_s = 0.0, delegating_s = 0.0, pure_s = 0.0;
  std::size_t periods = 0;
  for (auto _ : state) {
    double t0 = ThreadCpu_s();
    const py::object a = run(experiment);
    const double t1 = ThreadCpu_s();
    const py::object b = run(experiment, delegating);
    const double t2 = ThreadCpu_s();
    const py::object c = run(experiment, pure);
    const double t3 = ThreadCpu_s();
    cpp_s += t1 - t0;
    delegating_s += t2 - t1;
    pure_s += t3 - t2;
    periods = py::len(a.attr("log"));
    // the delegating controller's log is the C++ one, byte for byte
    if (!a.attr("log").attr("tobytes")().equal(b.attr("log").attr("tobytes")())) {
      state.SkipWithError("the delegating controller's log differs from the C++ run's");
      break;
    }
    state.SetIterationTime(t3 - t0);
  }
  const auto n = static_cast<double>(state.iterations());
  const double p = n * static_cast<double>(periods);
  state.counters["cpp_ms"] = 1e3 * cpp_s / n;
  state.counters["delegating_ms"] = 1e3 * delegating_s / n;
  state.counters["pure_python_ms"] = 1e3 * pure_s / n;
  state.counters["x_delegating"] = delegating_s / cpp_s;
  state.counters["x_pure_python"] = pure_s / cpp_s;
  state.counters["delegating_us_per_period"] = 1e6 * (delegating_s - cpp_s) / p;
  state.counters["pure_python_us_per_period"] = 1e6 * (pure_s - cpp_s) / p;
}

BENCHMARK(BM_PythonController)->Unit(benchmark::kMillisecond)->UseManualTime();

}  // namespace

int main(int argc, char** argv) {
  const py::scoped_interpreter interpreter;
  benchmark::Initialize(&argc, argv);
  if (benchmark::ReportUnrecognizedArguments(argc, argv)) return 1;
  benchmark::RunSpecifiedBenchmarks();
  benchmark::Shutdown();
  return 0;
}
