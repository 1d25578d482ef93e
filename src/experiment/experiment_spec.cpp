#include "pneumarm/experiment/experiment_spec.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>

#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/config/input_error.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/control/table2.hpp"
#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/robot_config.hpp"
#include "pneumarm/sim/steiner_from_model.hpp"

namespace pneumarm::experiment {
namespace {

using config::Range;
using config::YamlSection;

// a joint reference: `table2`, `{constant: v}` or `{segments: [{t_begin_s, t_end_s,
// hold: v} | {t_begin_s, t_end_s, from: a, to: b}]}`
control::Trajectory ReadTrajectory(YamlSection& parent, const std::string& key,
                                   control::Trajectory (*table2)()) {
  if (!parent.Has(key)) return control::Trajectory::Constant(0.0);
  if (parent.IsScalar(key)) {
    // a bare name selects the built-in Table 2 reference of the joint
    const std::string name = parent.String(key);
    if (name != "table2" || table2 == nullptr) {
      parent.Fail(key, std::string("expected ") + (table2 ? "'table2', " : "") +
                           "{constant: value} or {segments: [...]}, got '" + name + "'");
    }
    return table2();
  }
  YamlSection s = parent.Section(key);
  if (s.Has("constant")) {
    const double value = s.Number("constant", Range::kAny, "m or rad");
    s.Finish();
    return control::Trajectory::Constant(value);
  }
  std::vector<control::TrajectorySegment> segments;
  for (YamlSection& seg : s.List("segments")) {
    const double t0 = seg.Number("t_begin_s", Range::kNonNegative, "s");
    const double t1 = seg.Number("t_end_s", Range::kNonNegative, "s");
    if (!(t1 > t0)) seg.Fail("t_end_s", "must be after t_begin_s");
    if (seg.Has("hold")) {
      segments.push_back(
          control::TrajectorySegment::Plateau(t0, t1, seg.Number("hold", Range::kAny, "")));
    } else {
      const double from = seg.Number("from", Range::kAny, "");
      const double to = seg.Number("to", Range::kAny, "");
      segments.push_back(control::TrajectorySegment::MinimumJerk(t0, t1, from, to));
    }
    seg.Finish();
  }
  s.Finish();
  try {
    return control::Trajectory(std::move(segments));
  } catch (const std::invalid_argument& e) {
    parent.Fail(key, e.what());
  }
}

control::LowPassConfig ReadFilter(YamlSection& s, const std::string& key) {
  control::LowPassConfig f;
  YamlSection fs = s.OptionalSection(key);
  f.cutoff_hz = fs.Number("cutoff_hz", 0.0, Range::kNonNegative, "Hz");
  const std::string order = fs.Choice("order", {"first", "butterworth2"}, "first");
  f.order = order == "first" ? control::LowPassOrder::kFirst : control::LowPassOrder::kButterworth2;
  fs.Finish();
  return f;
}

void ReadController(YamlSection& root, ExperimentSpec& spec) {
  YamlSection c = root.Section("controller");
  const std::string type = c.Choice("type", {"spva", "ppva", "ppva_mujoco", "open_loop"});
  spec.controller = type == "spva"          ? ControllerKind::kSpva
                    : type == "ppva"        ? ControllerKind::kPpva
                    : type == "ppva_mujoco" ? ControllerKind::kPpvaMujoco
                                            : ControllerKind::kOpenLoop;
  control::PvaConfig& pva = spec.pva;
  pva.mode = spec.controller == ControllerKind::kSpva ? control::PvaMode::kFixed
                                                      : control::PvaMode::kScheduled;
  pva.nominal_mass_kg = c.Number("nominal_mass_kg", pva.nominal_mass_kg, Range::kPositive, "kg");
  YamlSection poles = c.OptionalSection("poles");
  pva.poles.max_overshoot =
      poles.Number("max_overshoot", pva.poles.max_overshoot, Range::kFraction, "");
  pva.poles.settling_time_s =
      poles.Number("settling_time_s", pva.poles.settling_time_s, Range::kPositive, "s");
  pva.poles.third_pole_ratio =
      poles.Number("third_pole_ratio", pva.poles.third_pole_ratio, Range::kPositive, "");
  pva.poles.damping_ratio =
      poles.Number("damping_ratio", pva.poles.damping_ratio, Range::kFraction, "");
  poles.Finish();
  YamlSection diff = c.OptionalSection("differentiator");
  pva.differentiator.velocity_filter = ReadFilter(diff, "velocity_filter");
  pva.differentiator.acceleration_filter = ReadFilter(diff, "acceleration_filter");
  diff.Finish();
  YamlSection dz = c.OptionalSection("dead_zone");
  pva.dead_zone.dead_zone_estimate_v =
      dz.Number("estimate_v", pva.dead_zone.dead_zone_estimate_v, Range::kNonNegative, "V");
  pva.dead_zone.linear_band_v =
      dz.Number("linear_band_v", pva.dead_zone.linear_band_v, Range::kPositive, "V");
  pva.dead_zone.saturation_v =
      dz.Number("saturation_v", pva.dead_zone.saturation_v, Range::kPositive, "V");
  dz.Finish();
  if (spec.controller == ControllerKind::kOpenLoop) {
    for (YamlSection& seg : c.List("schedule")) {
      ValveScheduleSegment v;
      v.t_begin_s = seg.Number("t_begin_s", Range::kNonNegative, "s");
      v.t_end_s = seg.Number("t_end_s", Range::kNonNegative, "s");
      if (!(v.t_end_s > v.t_begin_s)) seg.Fail("t_end_s", "must be after t_begin_s");
      if (seg.Has("u_v")) {
        v.u_begin_v = v.u_end_v = seg.Number("u_v", Range::kAny, "V");
      } else {
        v.u_begin_v = seg.Number("u_begin_v", Range::kAny, "V");
        v.u_end_v = seg.Number("u_end_v", Range::kAny, "V");
      }
      const double limit_v = spec.pneumatics.valve.max_command_v;
      if (std::abs(v.u_begin_v) > limit_v || std::abs(v.u_end_v) > limit_v) {
        seg.Fail(
            seg.Has("u_v") ? "u_v" : (std::abs(v.u_begin_v) > limit_v ? "u_begin_v" : "u_end_v"),
            "outside the valve's range of +-" + std::to_string(limit_v) + " V");
      }
      seg.Finish();
      spec.valve_schedule.push_back(v);
    }
  }
  c.Finish();
  pva.differentiator.period_s = spec.control_period_s;
  // the controller checks its own settings; report them against the file
  try {
    control::PvaController check(pva);
  } catch (const std::invalid_argument& e) {
    throw InputError(spec.file.string() + ": controller: " + e.what());
  }
}

// a numeric mass case names the equivalent mass [kg] of a fixed pose: joints 3 and 4
// must be held, and the model's Steiner mass there must be that mass
void CheckMassCase(const ExperimentSpec& spec) {
  char* end = nullptr;
  const double mass_kg = std::strtod(spec.mass_case.c_str(), &end);
  if (end == spec.mass_case.c_str() || *end != '\0') return;  // "variable" or free text
  const std::string where = spec.file.string() + ": mass_case " + spec.mass_case + " kg: ";
  if (spec.joint3.segments().size() != 1 || spec.joint4.segments().size() != 1) {
    throw InputError(where +
                     "a fixed mass needs joints 3 and 4 held: trajectories.joint3 and "
                     "trajectories.joint4 must be {constant: value}");
  }
  const sim::Model model = sim::Model::LoadXml(spec.model_file);
  const sim::ArmLayout layout = sim::ReadArmLayout(model.get(), spec.model_file.string());
  const inertia::SteinerParams steiner =
      sim::SteinerParamsFromModel(model.get(), layout, spec.model_file.string());
  const double q3 = spec.joint3.Sample(0.0).position;
  const double q4 = spec.joint4.Sample(0.0).position;
  const double at_pose_kg = inertia::SteinerEquivalentMass(steiner, q3, q4).total_kg;
  if (std::abs(at_pose_kg - mass_kg) > 5e-3 * mass_kg) {
    char msg[256];
    std::snprintf(msg, sizeof msg,
                  "the model's equivalent mass at q3 = %.4g m, q4 = %.4g rad is %.2f kg, not "
                  "%.2f kg (outside the model, or the pose does not give it)",
                  q3, q4, at_pose_kg, mass_kg);
    throw InputError(where + msg);
  }
}

}  // namespace

const char* ControllerName(ControllerKind kind) {
  switch (kind) {
    case ControllerKind::kSpva:
      return "spva";
    case ControllerKind::kPpva:
      return "ppva";
    case ControllerKind::kPpvaMujoco:
      return "ppva_mujoco";
    case ControllerKind::kOpenLoop:
      return "open_loop";
  }
  return "unknown";
}

double ValveScheduleAt(const std::vector<ValveScheduleSegment>& schedule, double t_s) {
  for (const ValveScheduleSegment& s : schedule) {
    if (t_s >= s.t_begin_s && t_s < s.t_end_s) {
      const double f = (t_s - s.t_begin_s) / (s.t_end_s - s.t_begin_s);
      return s.u_begin_v + f * (s.u_end_v - s.u_begin_v);
    }
  }
  return 0.0;
}

void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec) {
  YamlSection robot = YamlSection::LoadFile(robot_file);
  YamlSection pneumatics = robot.Section("pneumatics");
  spec->pneumatics = sim::ReadPneumatics(pneumatics);
  YamlSection sensors = robot.Section("sensors");
  spec->sensors = sim::ReadSensors(sensors);
  robot.Finish();
  spec->robot_file = robot_file;
}

ExperimentSpec LoadExperiment(const std::filesystem::path& file) {
  YamlSection root = YamlSection::LoadFile(file);
  ExperimentSpec spec;
  spec.file = file;
  spec.name = root.String("name", file.stem().string());
  spec.mass_case = root.String("mass_case", "custom");
  spec.model_file =
      root.Has("model") ? root.ResolvePath("model") : config::DataPath("mjcf/scene.xml");
  spec.robot_file =
      root.Has("robot") ? root.ResolvePath("robot") : config::DataPath("config/robot.yaml");
  spec.duration_s = root.Number("duration_s", spec.duration_s, Range::kPositive, "s");
  spec.control_period_s =
      root.Number("control_period_s", spec.control_period_s, Range::kPositive, "s");
  spec.physics_timestep_s =
      root.Number("physics_timestep_s", spec.physics_timestep_s, Range::kPositive, "s");
  if (spec.physics_timestep_s > spec.control_period_s) {
    root.Fail("physics_timestep_s", "must not exceed control_period_s");
  }
  spec.seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, 1 << 30));

  ApplyRobotProfile(spec.robot_file, &spec);

  ReadController(root, spec);

  YamlSection traj = root.OptionalSection("trajectories");
  spec.joint1 = traj.Has("joint1") ? ReadTrajectory(traj, "joint1", &control::Table2Joint1)
                                   : control::Table2Joint1();
  spec.joint2 = ReadTrajectory(traj, "joint2", nullptr);
  spec.joint3 = ReadTrajectory(traj, "joint3", &control::Table2Joint3);
  spec.joint4 = ReadTrajectory(traj, "joint4", &control::Table2Joint4);
  spec.joint5 = ReadTrajectory(traj, "joint5", nullptr);
  traj.Finish();
  root.Finish();
  CheckMassCase(spec);
  return spec;
}

}  // namespace pneumarm::experiment
