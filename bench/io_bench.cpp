// The hardware path's timing: the Modbus TCP traffic of one control period on
// loopback (read the input registers, write the holding registers) against the
// emulated unit, and the wake-up jitter of the real-time loop at 1.8 ms.

#include <benchmark/benchmark.h>

#include <atomic>
#include <thread>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/emulator/device_model.hpp"
#include "pneumarm/emulator/modbus_server.hpp"
#include "pneumarm/io/hw/modbus_tcp_plant.hpp"
#include "pneumarm/io/hw/rt_loop.hpp"
#include "pneumarm/sim/sim_plant.hpp"

namespace {

using namespace pneumarm;

const char* const kExperiment = PNEUMARM_SOURCE_DIR "/config/experiments/variable_ppva.yaml";

// one period's Modbus traffic (a read of 14 input registers and a write of 3 holding
// registers) from a ModbusTcpPlant to the emulated unit served by a thread
void BM_ModbusPeriodRoundTrip(benchmark::State& state) {
  const experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  emulator::DeviceOptions device_options;
  device_options.watchdog_timeout_s = 3600.0;
  emulator::DeviceModel device(spec, model, device_options);
  emulator::ModbusServer server("127.0.0.1", 0, device, emulator::ServerFaults{}, spec.control_period_s);
  std::atomic<bool> stop{false};
  std::thread serving([&] { server.Serve([&] { return stop.load(); }); });

  io::ModbusTcpOptions options;
  options.port = server.port();
  options.response_timeout_s = 1.0;
  io::ModbusTcpPlant plant(options);
  if (plant.Configure() != io::PlantError::kOk || plant.Activate() != io::PlantError::kOk) {
    state.SkipWithError(plant.error_detail());
  }
  io::PlantReading sample;
  for (auto _ : state) {
    if (plant.Read(sample) != io::PlantError::kOk || plant.Write(0.0) != io::PlantError::kOk) {
      state.SkipWithError(plant.error_detail());
      break;
    }
  }
  plant.Deactivate();
  stop = true;
  serving.join();
}
BENCHMARK(BM_ModbusPeriodRoundTrip)->Unit(benchmark::kMicrosecond)->UseRealTime();

// the real-time loop paced at the experiment's 1.8 ms over the in-process simulation
// for 5 s; counters: wake-up lateness p50/p99/max [us] and overruns
void BM_RtLoopJitter(benchmark::State& state) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(kExperiment);
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  io::RtLoopOptions options;
  options.period_s = spec.control_period_s;
  options.duration_s = 5.0;
  options.limits.min_position_m = 0.0;
  options.limits.max_position_m = 0.45;
  options.limits.max_overrun_streak = 1000000;
  options.realtime = state.range(0) != 0;
  io::RtLoopResult result;
  for (auto _ : state) {
    sim::SimPlant plant(model, experiment::SimPlantConfigOf(spec));
    plant.Configure();
    control::ControlCycle cycle(experiment::CycleSpecOf(spec), model.steiner());
    result = io::RunRtLoop(plant, cycle, options);
  }
  state.counters["p50_us"] = result.jitter.p50_us;
  state.counters["p99_us"] = result.jitter.p99_us;
  state.counters["max_us"] = result.jitter.max_us;
  state.counters["overruns"] = static_cast<double>(result.jitter.overruns);
  state.counters["sched_fifo"] = result.realtime.sched_fifo ? 1 : 0;
  state.counters["mlockall"] = result.realtime.memory_locked ? 1 : 0;
}
BENCHMARK(BM_RtLoopJitter)
    ->Arg(0)
    ->Arg(1)
    ->ArgName("realtime")
    ->Iterations(1)
    ->Unit(benchmark::kMillisecond)
    ->UseRealTime();

}  // namespace
