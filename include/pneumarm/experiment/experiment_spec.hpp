#pragma once
// A run described in YAML (config/experiments/*.yaml): model, robot parameters,
// controller, trajectories, timing. Loaded and validated in one place; every bad
// value is an InputError naming the file and the key.

#include <cstdint>
#include <filesystem>
#include <optional>
#include <string>
#include <vector>

#include "pneumarm/control/pva_controller.hpp"
#include "pneumarm/control/trajectory.hpp"
#include "pneumarm/pneumatics/pneumatic_actuator.hpp"
#include "pneumarm/sim/sensors.hpp"

namespace pneumarm::experiment {

// which controller drives the valve
enum class ControllerKind {
  kSpva,         // fixed gains at the nominal mass
  kPpva,         // gains scheduled on the Steiner equivalent mass of the measured q3, q4
  kPpvaMujoco,   // gains scheduled on MuJoCo's own equivalent mass (what Steiner costs)
  kOpenLoop,     // a valve-voltage schedule, no feedback
};

// "spva", "ppva", "ppva_mujoco", "open_loop"
const char* ControllerName(ControllerKind kind);

// one piece of an open-loop valve schedule: from t_begin_s the voltage ramps
// linearly from u_begin_v to u_end_v until t_end_s (a step when they are equal)
struct ValveScheduleSegment {
  double t_begin_s = 0.0;
  double t_end_s = 0.0;
  double u_begin_v = 0.0;
  double u_end_v = 0.0;
};

struct ExperimentSpec {
  std::string name;               // the file's stem unless `name:` is given
  std::filesystem::path file;     // where it was read from
  std::string mass_case;          // "86.5", "134", "180.5", "variable" or free text
  std::filesystem::path model_file;   // MJCF scene
  std::filesystem::path robot_file;   // robot.yaml (pneumatics, sensors)
  pneumatics::ActuatorParams pneumatics;
  sim::SensorParams sensors;
  double duration_s = 60.0;
  double control_period_s = 1.8e-3;    // paper: 1.8 ms
  double physics_timestep_s = 4.5e-4;  // 4 physics steps per control period
  std::uint64_t seed = 1;
  ControllerKind controller = ControllerKind::kPpva;
  control::PvaConfig pva;              // used unless open loop
  std::vector<ValveScheduleSegment> valve_schedule;  // open loop only
  // references of joints 1 (piston position y [m]) and 2-5 [m, rad]; in YAML under
  // `trajectories:` each is `table2` (joints 1, 3, 4), `{constant: v}` or `{segments:
  // [...]}`; an absent joint 1 follows Table 2, an absent joint 2-5 is held at 0
  control::Trajectory joint1 = control::Trajectory::Constant(0.225);
  control::Trajectory joint2 = control::Trajectory::Constant(0.0);
  control::Trajectory joint3 = control::Trajectory::Constant(0.0);
  control::Trajectory joint4 = control::Trajectory::Constant(0.0);
  control::Trajectory joint5 = control::Trajectory::Constant(0.0);
};

// reads and validates an experiment file (relative paths inside it are relative to it)
ExperimentSpec LoadExperiment(const std::filesystem::path& file);

// replaces the spec's robot parameters (pneumatics, sensors) with those of another
// robot profile (e.g. config/robot_rig.yaml); throws InputError naming file and key
void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec);

// the valve voltage of an open-loop schedule at t_s [V] (0 outside every segment)
double ValveScheduleAt(const std::vector<ValveScheduleSegment>& schedule, double t_s);

}  // namespace pneumarm::experiment
