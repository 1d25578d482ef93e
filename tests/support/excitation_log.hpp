#pragma once
// Logs for the identification's tests and benchmarks: the shipped PRBS excitation
// (config/experiments/excitation_prbs_134.yaml) run by the real simulator (MuJoCo, the
// pneumatic actuator, the sensors' noise and quantisation), its rows turned into the
// signals `pneumarm identify` reads from a log (t, u, y, p1, p2, mE_steiner), checked.
// Header only: bench/ includes it as well as tests/.

#include <cmath>
#include <fstream>
#include <string>
#include <vector>

#include "pneumarm/experiment/runner.hpp"
#include "pneumarm/identify/linear_fit.hpp"
#include "pneumarm/identify/log_signals.hpp"

namespace pneumarm::testing {

// the shipped PRBS excitation experiment
inline std::string PrbsExperimentFile() {
  return std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/excitation_prbs_134.yaml";
}

// the shipped excitation for the friction: the same PRBS with 100 ms bits
inline std::string FrictionExperimentFile() {
  return std::string(PNEUMARM_SOURCE_DIR) + "/config/experiments/excitation_friction_134.yaml";
}

// the shipped PRBS excitation, `duration_s` long [s]
inline experiment::ExperimentSpec PrbsExcitation(double duration_s) {
  experiment::ExperimentSpec spec = experiment::LoadExperiment(PrbsExperimentFile());
  spec.duration_s = duration_s;
  return spec;
}

// the small excitation of the ideal plant, which has no dead zone to overcome: a
// +-0.1 V doublet PRBS of 40 ms bits (seed 12) from 0.2 s to the end, under a 0.25 V/m
// hold loop (stable while b0 k < a1 a2, Routh on eq. 4: k_q x1.5 with C_f x0.7 at
// 180.5 kg allows k < 0.38 V/m), keeping the piston near mid-stroke
inline void UseSmallPrbs(experiment::ExperimentSpec* spec) {
  experiment::PrbsExcitation prbs;
  prbs.t_begin_s = 0.2;
  prbs.t_end_s = spec->duration_s;
  prbs.amplitude_v = 0.1;
  prbs.bit_period_s = 0.04;
  prbs.seed = 12;
  prbs.doublet = true;
  spec->valve_schedule = experiment::PrbsSegments(prbs);
  spec->position_hold_gain_v_per_m = 0.25;
}

// the command of a square wave: `high_v` [V] for the first `high_periods` of every
// `cycle_periods` control periods, `low_v` for the rest
struct SquareWave {
  int high_periods = 30;
  int cycle_periods = 60;
  double high_v = 0.05;
  double low_v = -0.05;
};

// a noise-free log `file` of `samples` periods of 1.8 ms: the linear model (eq. 4) driven
// by `wave` from rest at mid-stroke (0.225 m), the command delayed by `delay_periods`
inline identify::LogSignals LinearModelLog(const std::string& file,
                                           const control::LinearModel& model, int samples,
                                           const SquareWave& wave, int delay_periods = 0) {
  identify::LogSignals log;
  log.file = file;
  log.period_s = 1.8e-3;
  for (int k = 0; k < samples; ++k) {
    log.t_s.push_back(k * log.period_s);
    log.u_v.push_back(k % wave.cycle_periods < wave.high_periods ? wave.high_v : wave.low_v);
  }
  log.y_m = identify::SimulateLinearModel(model, 0.0, {0.225, 0.0, 0.0}, log.u_v, log.period_s,
                                          delay_periods);
  return log;
}

// LinearModelLog written to the file `path` as a rig's logger writes it: columns t, y_d,
// y, e, u (no chamber pressures, no mass), y quantised to the encoder's 5 um; returns `path`
inline std::string WriteLinearModelLog(const std::string& path, const control::LinearModel& model,
                                       int samples, const SquareWave& wave) {
  const identify::LogSignals log = LinearModelLog(path, model, samples, wave);
  std::ofstream out(path);
  out << "t,y_d,y,e,u\n";
  for (std::size_t k = 0; k < log.u_v.size(); ++k) {
    out << log.t_s[k] << ",0.225," << std::round(log.y_m[k] / 5e-6) * 5e-6 << ",0,"
        << log.u_v[k] << "\n";
  }
  return path;
}

// a run's rows as a log's signals, checked by CheckLogSignals; `file` names the log in
// the messages
inline identify::LogSignals SignalsOf(const std::vector<io::LogRow>& rows,
                                      const std::string& file) {
  identify::LogSignals s;
  s.file = file;
  for (const io::LogRow& r : rows) {
    s.t_s.push_back(r.t_s);
    s.u_v.push_back(r.u_v);
    s.y_m.push_back(r.y_m);
    s.p1_pa.push_back(r.p1_pa);
    s.p2_pa.push_back(r.p2_pa);
    s.mass_kg.push_back(r.me_steiner_kg);
  }
  identify::CheckLogSignals(s, {});
  return s;
}

// the rows of a run of `spec`
inline std::vector<io::LogRow> RunRows(const experiment::ExperimentSpec& spec) {
  const sim::ArmModel model = experiment::BuildArmModel(spec);
  return experiment::RunExperiment(spec, model);
}

// the signals of a run of `spec`
inline identify::LogSignals RunLog(const experiment::ExperimentSpec& spec,
                                   const std::string& file) {
  return SignalsOf(RunRows(spec), file);
}

}  // namespace pneumarm::testing
