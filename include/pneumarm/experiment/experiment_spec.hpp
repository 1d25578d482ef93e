#pragma once
// A run described in YAML (config/experiments/*.yaml): model, robot parameters,
// controller, trajectories, timing. Loaded and validated in one place; every bad
// value is an InputError naming the file and the key.

#include <cstdint>
#include <filesystem>
#include <functional>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "pneumarm/control/control_cycle.hpp"
#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/control/trajectory.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"
#include "pneumarm/sim/belt.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/sensors.hpp"

namespace pneumarm::experiment {

// the controller kinds and the open-loop schedule are the control cycle's
using control::ControllerKind;
using control::ControllerName;
using control::ValveScheduleAt;
using control::ValveScheduleSegment;

// a pseudo-random binary excitation: from t_begin_s to t_end_s the voltage is
// offset_v +- amplitude_v, each sign held for bit_period_s and drawn from a seeded
// generator (mt19937_64, the top bit of each draw, so the same seed gives the same
// sequence on every platform); with `doublet` every bit is followed by its negative,
// so a pure integrator comes back to where it started after each pair
struct PrbsExcitation {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  double amplitude_v = 0.0;
  double offset_v = 0.0;
  double bit_period_s = 0.0;
  std::uint64_t seed = 1;
  bool doublet = false;
};

// the PRBS as step segments of one bit each (the last bit cut at t_end_s)
std::vector<ValveScheduleSegment> PrbsSegments(const PrbsExcitation& prbs);

struct ExperimentSpec {
  std::string name;               // the file's stem unless `name:` is given
  std::filesystem::path file;     // where it was read from
  std::string mass_case;          // "86.5", "134", "180.5", "variable" or free text
  std::filesystem::path model_file;   // MJCF scene
  std::filesystem::path robot_file;   // robot.yaml (pneumatics, sensors)
  // model_file as the loader compiled it to check the trajectories and the mass case
  // (the rigid arm, no pneumatic parameters written); BuildArmModel starts from a copy
  // of it instead of compiling the file again, unless the belt is flexible. Shared by
  // copies of the spec, never modified
  std::shared_ptr<const sim::Model> compiled_model;
  pneumatics::ActuatorParams pneumatics;
  sim::SensorParams sensors;
  sim::BeltParams belt;                // the profile's `belt:` (rigid unless it says)
  double duration_s = 60.0;
  double control_period_s = 1.8e-3;    // paper: 1.8 ms
  // physics step [s] when the key is absent: the MJCF's 0.45 ms, 4 steps per control
  // period (the open-loop and excitation runs set the same); the Table 3 runs set 1.8 ms,
  // one step per period, their pneumatic states sub-stepped 4 x 0.45 ms (robot.yaml)
  double physics_timestep_s = 4.5e-4;
  std::uint64_t seed = 1;
  ControllerKind controller = ControllerKind::kPpva;
  control::PvaConfig pva;              // used unless open loop
  std::vector<ValveScheduleSegment> valve_schedule;  // open loop only
  // open loop only: a slow position loop added to the schedule, u = schedule +
  // gain (y_d - y), clamped to the valve's range, that keeps an excitation near the
  // joint 1 reference [V/m] (0: none)
  double position_hold_gain_v_per_m = 0.0;
  // references of joints 1 (piston position y [m]) and 2-5 [m, rad]; in YAML under
  // `trajectories:` each is `table2` (joints 1, 3, 4), `{constant: v}` or `{segments:
  // [...]}`; an absent joint 1 follows Table 2, an absent joint 2-5 is held at 0
  control::Trajectory joint1 = control::Trajectory::Constant(0.225);
  control::Trajectory joint2 = control::Trajectory::Constant(0.0);
  control::Trajectory joint3 = control::Trajectory::Constant(0.0);
  control::Trajectory joint4 = control::Trajectory::Constant(0.0);
  control::Trajectory joint5 = control::Trajectory::Constant(0.0);
};

// the most physics steps one control period may take: control_period_s /
// physics_timestep_s is a whole number in [1, kMaxStepsPerPeriod]
inline constexpr int kMaxStepsPerPeriod = 10000;


// reads and validates an experiment file (relative paths inside it are relative to
// it): every key's type and range, the timestep dividing the control period, the
// duration within the log's memory, each trajectory within its joint's range in the
// model (joint 1: the piston's stroke)
ExperimentSpec LoadExperiment(const std::filesystem::path& file);

// what the control cycle of `spec` runs: controller, schedule, references
control::CycleSpec CycleSpecOf(const ExperimentSpec& spec);

// the content of the robot file an experiment names, given its resolved path
using RobotTreeSource = std::function<YAML::Node(const std::filesystem::path& robot_file)>;

// the same from YAML already parsed (e.g. edited copies of the files): `experiment` is
// the content of `file`, which names it in messages and resolves its relative paths;
// `robot_tree` gives the content of the robot file; validated exactly as from files
ExperimentSpec LoadExperiment(const std::filesystem::path& file, const YAML::Node& experiment,
                              const RobotTreeSource& robot_tree);

// replaces the spec's robot parameters (pneumatics, sensors) with those of another
// robot profile (e.g. config/robot_rig.yaml); throws InputError naming file and key
void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec);

}  // namespace pneumarm::experiment
