#include "pneumarm/experiment/experiment_spec.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <functional>
#include <random>
#include <stdexcept>

#include "pneumarm/config/data_paths.hpp"
#include "pneumarm/input_error.hpp"
#include "pneumarm/config/yaml_section.hpp"
#include "pneumarm/control/table2.hpp"
#include "pneumarm/io/hw/run_log.hpp"
#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/linearization.hpp"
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
  } catch (const InputError& e) {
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

// the robot profile's optional `controller_design:` section: the eq. 5 values the PVA
// controllers are designed with and the driver's dead-zone estimate, when the profile
// was identified from the rig (`pneumarm identify --model piston --robot-out`); without
// it the design is the paper's, on Table 1 (the plant may differ: robot_rig.yaml)
void ReadControllerDesign(YamlSection& robot, const pneumatics::ActuatorParams& plant,
                          control::PvaConfig* pva) {
  pva->plant = control::PlantModelParams{};
  if (!robot.Has("controller_design")) return;
  YamlSection d = robot.Section("controller_design");
  pva->plant = sim::Eq5Params(plant);
  pva->plant.flow_gain_kg_per_s_v = d.Number("flow_gain_kg_per_s_v", Range::kPositive, "kg/(s V)");
  pva->plant.viscous_friction_n_s_per_m =
      d.Number("viscous_n_s_per_m", Range::kNonNegative, "N s/m");
  pva->dead_zone.dead_zone_estimate_v = d.Number(
      "dead_zone_estimate_v", pva->dead_zone.dead_zone_estimate_v, Range::kNonNegative, "V");
  d.Finish();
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
  pva.mass_estimate_scale =
      c.Number("mass_estimate_scale", pva.mass_estimate_scale, Range::kPositive, "");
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
    const double limit_v = spec.pneumatics.valve.max_command_v;
    const std::string range = "outside the valve's range of +-" + std::to_string(limit_v) + " V";
    spec.position_hold_gain_v_per_m =
        c.Number("position_hold_gain_v_per_m", 0.0, Range::kNonNegative, "V/m");
    for (YamlSection& seg : c.List("schedule")) {
      const double t_begin_s = seg.Number("t_begin_s", Range::kNonNegative, "s");
      const double t_end_s = seg.Number("t_end_s", Range::kNonNegative, "s");
      if (!(t_end_s > t_begin_s)) seg.Fail("t_end_s", "must be after t_begin_s");
      if (seg.Has("prbs")) {
        YamlSection ps = seg.Section("prbs");
        PrbsExcitation prbs;
        prbs.t_begin_s = t_begin_s;
        prbs.t_end_s = t_end_s;
        prbs.amplitude_v = ps.Number("amplitude_v", Range::kPositive, "V");
        prbs.offset_v = ps.Number("offset_v", 0.0, Range::kAny, "V");
        prbs.bit_period_s = ps.Number("bit_period_s", Range::kPositive, "s");
        prbs.seed = static_cast<std::uint64_t>(ps.Integer("seed", 1, 0, 1 << 30));
        prbs.doublet = ps.Boolean("doublet", false);
        if (std::abs(prbs.offset_v) + prbs.amplitude_v > limit_v) {
          ps.Fail("amplitude_v", "offset_v +- amplitude_v is " + range);
        }
        if (prbs.bit_period_s < spec.control_period_s) {
          ps.Fail("bit_period_s", "must be at least control_period_s");
        }
        ps.Finish();
        seg.Finish();
        for (const ValveScheduleSegment& v : PrbsSegments(prbs)) spec.valve_schedule.push_back(v);
        continue;
      }
      ValveScheduleSegment v;
      v.t_begin_s = t_begin_s;
      v.t_end_s = t_end_s;
      if (seg.Has("u_v")) {
        v.u_begin_v = v.u_end_v = seg.Number("u_v", Range::kAny, "V");
      } else {
        v.u_begin_v = seg.Number("u_begin_v", Range::kAny, "V");
        v.u_end_v = seg.Number("u_end_v", Range::kAny, "V");
      }
      if (std::abs(v.u_begin_v) > limit_v || std::abs(v.u_end_v) > limit_v) {
        seg.Fail(
            seg.Has("u_v") ? "u_v" : (std::abs(v.u_begin_v) > limit_v ? "u_begin_v" : "u_end_v"),
            range);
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
  } catch (const InputError& e) {
    throw InputError(spec.file.string() + ": controller: " + e.what());
  }
}

// physics_timestep_s divides control_period_s into whole steps, at most kMaxStepsPerPeriod
void CheckTimestep(YamlSection& root, const ExperimentSpec& spec) {
  const double ratio = spec.control_period_s / spec.physics_timestep_s;
  if (!(ratio >= 1.0 - 1e-9)) root.Fail("physics_timestep_s", "must not exceed control_period_s");
  if (ratio > kMaxStepsPerPeriod + 0.5) {
    root.Fail("physics_timestep_s", "must be at least control_period_s / " +
                                        std::to_string(kMaxStepsPerPeriod) +
                                        " (at most " + std::to_string(kMaxStepsPerPeriod) +
                                        " physics steps per control period)");
  }
  const double steps = std::round(ratio);
  if (std::abs(ratio - steps) > 1e-9 * steps) {
    char msg[200];
    std::snprintf(msg, sizeof msg,
                  "must divide control_period_s (%.6g s) into a whole number of steps, "
                  "not %.6g",
                  spec.control_period_s, ratio);
    root.Fail("physics_timestep_s", msg);
  }
}

// what a trajectory reaches: each segment's polynomial at 64 points of its span, and
// its two ends (minimum-jerk transitions and plateaus have their extremes there)
void CheckTrajectoryRange(const ExperimentSpec& spec, const control::Trajectory& trajectory,
                          const std::string& joint, double lo, double hi, const char* unit) {
  constexpr int kSamples = 64;
  for (const control::TrajectorySegment& seg : trajectory.segments()) {
    for (int i = 0; i <= kSamples; ++i) {
      const double t_s = seg.t_begin_s + (seg.t_end_s - seg.t_begin_s) * i / kSamples;
      const double q = trajectory.Sample(t_s).position;
      if (q < lo - 1e-12 || q > hi + 1e-12) {
        char msg[320];
        std::snprintf(msg, sizeof msg,
                      ": trajectories.%s: reaches %.6g %s at t = %.6g s, outside the range "
                      "[%.6g, %.6g] %s of %s in %s",
                      joint.c_str(), q, unit, t_s, lo, hi, unit,
                      joint == "joint1" ? "the piston's stroke (joint1 times the pulley radius)"
                                        : joint.c_str(),
                      spec.model_file.string().c_str());
        throw InputError(spec.file.string() + msg);
      }
    }
  }
}

// the stroke the robot file's cylinder gives (swept_volume_m3 / area_m2) is the piston
// travel the model's joint 1 allows (its range times the pulley radius), within 1 %
// (both shipped profiles: 0.450 m on both sides); otherwise the trajectory check below
// would blame the model for what a value in the robot file did
void CheckStrokeAgainstModel(const ExperimentSpec& spec, const mjModel* m,
                             const sim::ArmLayout& layout) {
  const int id = layout.joint_id[0];
  if (m->jnt_limited[id] == 0) return;
  const double model_stroke_m =
      layout.pulley_radius_m * (m->jnt_range[2 * id + 1] - m->jnt_range[2 * id]);
  const pneumatics::CylinderParams& c = spec.pneumatics.cylinder;
  const double stroke_m = pneumatics::Stroke_m(c);
  if (std::fabs(stroke_m - model_stroke_m) <= 0.01 * model_stroke_m) return;
  char msg[480];
  std::snprintf(msg, sizeof msg,
                ": pneumatics.cylinder.area_m2 (%.6g m^2) and swept_volume_m3 (%.6g m^3) give a "
                "stroke of %.6g m, but joint 1 of %s allows %.6g m of piston travel (its range "
                "times the pulley radius %.6g m); they must agree within 1 %%",
                c.area_m2, c.swept_volume_m3, stroke_m, spec.model_file.string().c_str(),
                model_stroke_m, layout.pulley_radius_m);
  throw InputError(spec.robot_file.string() + msg);
}

// every trajectory stays within its joint's range in the model (a joint without
// limits takes any value); joint 1's reference is the piston position [m]
void CheckTrajectoryRanges(const ExperimentSpec& spec, const mjModel* m,
                           const sim::ArmLayout& layout) {
  const control::Trajectory* joints[] = {&spec.joint1, &spec.joint2, &spec.joint3,
                                         &spec.joint4, &spec.joint5};
  const double stroke_m = pneumatics::Stroke_m(spec.pneumatics.cylinder);
  for (int j = 0; j < sim::kArmJoints; ++j) {
    const int id = layout.joint_id[j];
    const bool limited = m->jnt_limited[id] != 0;
    double lo = limited ? m->jnt_range[2 * id] : -INFINITY;
    double hi = limited ? m->jnt_range[2 * id + 1] : INFINITY;
    const char* unit = m->jnt_type[id] == mjJNT_SLIDE ? "m" : "rad";
    if (j == 0) {
      lo = limited ? 0.5 * stroke_m + layout.pulley_radius_m * lo : 0.0;
      hi = limited ? 0.5 * stroke_m + layout.pulley_radius_m * hi : stroke_m;
      unit = "m";
    }
    CheckTrajectoryRange(spec, *joints[j], "joint" + std::to_string(j + 1), lo, hi, unit);
  }
}

// a numeric mass case names the equivalent mass [kg] of a fixed pose: joints 3 and 4
// must be held, and the model's Steiner mass there must be that mass
void CheckMassCase(const ExperimentSpec& spec, const mjModel* m, const sim::ArmLayout& layout) {
  char* end = nullptr;
  const double mass_kg = std::strtod(spec.mass_case.c_str(), &end);
  if (end == spec.mass_case.c_str() || *end != '\0') return;  // "variable" or free text
  const std::string where = spec.file.string() + ": mass_case " + spec.mass_case + " kg: ";
  if (spec.joint3.segments().size() != 1 || spec.joint4.segments().size() != 1) {
    throw InputError(where +
                     "a fixed mass needs joints 3 and 4 held: trajectories.joint3 and "
                     "trajectories.joint4 must be {constant: value}");
  }
  const inertia::SteinerParams steiner =
      sim::SteinerParamsFromModel(m, layout, spec.model_file.string());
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

control::CycleSpec CycleSpecOf(const ExperimentSpec& spec) {
  control::CycleSpec c;
  c.controller = spec.controller;
  c.pva = spec.pva;
  c.valve_schedule = spec.valve_schedule;
  c.joint1 = spec.joint1;
  c.joint3 = spec.joint3;
  c.joint4 = spec.joint4;
  c.position_hold_gain_v_per_m = spec.position_hold_gain_v_per_m;
  c.max_command_v = spec.pneumatics.valve.max_command_v;
  return c;
}

std::vector<ValveScheduleSegment> PrbsSegments(const PrbsExcitation& prbs) {
  std::vector<ValveScheduleSegment> segments;
  std::mt19937_64 bits(prbs.seed);
  double sign = 1.0;
  for (long k = 0;; ++k) {
    const double t0 = prbs.t_begin_s + k * prbs.bit_period_s;
    if (t0 >= prbs.t_end_s - 1e-12) break;
    const double t1 = std::min(prbs.t_end_s, t0 + prbs.bit_period_s);
    if (!prbs.doublet || k % 2 == 0) {
      sign = (bits() >> 63) != 0 ? 1.0 : -1.0;
    } else {
      sign = -sign;
    }
    const double u_v = prbs.offset_v + sign * prbs.amplitude_v;
    segments.push_back({t0, t1, u_v, u_v});
  }
  return segments;
}

void ApplyRobotProfile(const std::filesystem::path& robot_file, ExperimentSpec* spec) {
  YamlSection robot = YamlSection::LoadFile(robot_file);
  YamlSection pneumatics = robot.Section("pneumatics");
  const pneumatics::PistonCoupling coupling = spec->pneumatics.coupling;  // the experiment's
  spec->pneumatics = sim::ReadPneumatics(pneumatics);
  spec->pneumatics.coupling = coupling;
  YamlSection sensors = robot.Section("sensors");
  spec->sensors = sim::ReadSensors(sensors);
  YamlSection belt = robot.OptionalSection("belt");
  spec->belt = sim::ReadBelt(belt);
  ReadControllerDesign(robot, spec->pneumatics, &spec->pva);
  robot.Finish();
  spec->robot_file = robot_file;
}

namespace {

// the one reading of an experiment, from its top-level section and its robot file's
ExperimentSpec ReadExperiment(
    YamlSection root, const std::filesystem::path& file,
    const std::function<YamlSection(const std::filesystem::path&)>& load_robot) {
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
  CheckTimestep(root, spec);
  const std::string coupling =
      root.Choice("physics_coupling", {"start_velocity", "position"}, "start_velocity");
  const std::string duration_problem =
      io::LogDurationProblem(spec.duration_s, spec.control_period_s);
  if (!duration_problem.empty()) root.Fail("duration_s", duration_problem);
  spec.seed = static_cast<std::uint64_t>(root.Integer("seed", 1, 0, 1 << 30));

  YamlSection robot = load_robot(spec.robot_file);
  YamlSection pneumatics = robot.Section("pneumatics");
  spec.pneumatics = sim::ReadPneumatics(pneumatics);
  spec.pneumatics.coupling = coupling == "position" ? pneumatics::PistonCoupling::kPosition
                                                    : pneumatics::PistonCoupling::kStartVelocity;
  YamlSection sensors = robot.Section("sensors");
  spec.sensors = sim::ReadSensors(sensors);
  YamlSection belt = robot.OptionalSection("belt");
  spec.belt = sim::ReadBelt(belt);
  ReadControllerDesign(robot, spec.pneumatics, &spec.pva);
  robot.Finish();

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
  auto model = std::make_shared<const sim::Model>(sim::Model::LoadXml(spec.model_file));
  const sim::ArmLayout layout = sim::ReadArmLayout(model->get(), spec.model_file.string());
  CheckStrokeAgainstModel(spec, model->get(), layout);
  CheckTrajectoryRanges(spec, model->get(), layout);
  CheckMassCase(spec, model->get(), layout);
  spec.compiled_model = std::move(model);
  return spec;
}

}  // namespace

ExperimentSpec LoadExperiment(const std::filesystem::path& file) {
  return ReadExperiment(YamlSection::LoadFile(file), file, &YamlSection::LoadFile);
}

ExperimentSpec LoadExperiment(const std::filesystem::path& file, const YAML::Node& experiment,
                              const RobotTreeSource& robot_tree) {
  if (!experiment.IsMap()) throw InputError(file.string() + ": expected a mapping at the top level");
  return ReadExperiment(YamlSection(experiment, file.string(), ""), file,
                        [&robot_tree](const std::filesystem::path& robot_file) {
                          const YAML::Node robot = robot_tree(robot_file);
                          if (!robot.IsMap()) {
                            throw InputError(robot_file.string() +
                                             ": expected a mapping at the top level");
                          }
                          return YamlSection(robot, robot_file.string(), "");
                        });
}

}  // namespace pneumarm::experiment
