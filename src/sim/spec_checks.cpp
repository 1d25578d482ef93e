#include "pneumarm/sim/spec_checks.hpp"

#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <string>
#include <vector>

#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/arm_layout.hpp"
#include "pneumarm/sim/steiner_from_model.hpp"

namespace pneumarm::sim {
namespace {

using spec::ExperimentSpec;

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
                             const ArmLayout& layout) {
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
                           const ArmLayout& layout) {
  const control::Trajectory* joints[] = {&spec.joint1, &spec.joint2, &spec.joint3,
                                         &spec.joint4, &spec.joint5};
  const double stroke_m = pneumatics::Stroke_m(spec.pneumatics.cylinder);
  for (int j = 0; j < kArmJoints; ++j) {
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
void CheckMassCase(const ExperimentSpec& spec, const mjModel* m, const ArmLayout& layout) {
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
      SteinerParamsFromModel(m, layout, spec.model_file.string());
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

// the times at which a trajectory is sampled for its extremes: each segment's span at
// 64 points (its ends included), and t = 0
void AddSampleTimes(const control::Trajectory& trajectory, std::vector<double>* times) {
  constexpr int kSamples = 64;
  times->push_back(0.0);
  for (const control::TrajectorySegment& seg : trajectory.segments()) {
    for (int i = 0; i <= kSamples; ++i) {
      times->push_back(seg.t_begin_s + (seg.t_end_s - seg.t_begin_s) * i / kSamples);
    }
  }
}

// a flexible belt's mode must be resolved by the physics step: omega h at most
// kBeltOmegaStepLimit at the run's lightest pose, where the mode is fastest
void CheckBeltTimestep(const ExperimentSpec& spec, const mjModel* m, const ArmLayout& layout) {
  if (spec.belt.model != spec::BeltModel::kFlexible) return;
  const double r2 = layout.pulley_radius_m * layout.pulley_radius_m;
  // the cylinder side: joint 1's armature (piston, clamp, belt, pulleys) at the piston
  const double cylinder_kg = m->dof_armature[layout.dof_adr[0]] / r2;
  const inertia::SteinerParams steiner =
      SteinerParamsFromModel(m, layout, spec.model_file.string());
  std::vector<double> times;
  AddSampleTimes(spec.joint3, &times);
  AddSampleTimes(spec.joint4, &times);
  double lightest_kg = INFINITY, q3_m = 0.0, q4_rad = 0.0;
  for (const double t_s : times) {
    const double q3 = spec.joint3.Sample(t_s).position;
    const double q4 = spec.joint4.Sample(t_s).position;
    const double kg = inertia::SteinerEquivalentMass(steiner, q3, q4).total_kg;
    if (kg < lightest_kg) {
      lightest_kg = kg;
      q3_m = q3;
      q4_rad = q4;
    }
  }
  // the arm side: the whole equivalent mass but the cylinder side
  const double arm_kg = lightest_kg - cylinder_kg;
  const double omega_rad_s =
      std::sqrt(spec.belt.stiffness_n_per_m * (1.0 / cylinder_kg + 1.0 / arm_kg));
  const double h_s = spec.physics_timestep_s;
  if (!(arm_kg > 0.0) || omega_rad_s * h_s <= kBeltOmegaStepLimit) return;
  // the largest step that divides the control period and resolves the mode
  const double steps = std::ceil(spec.control_period_s * omega_rad_s / kBeltOmegaStepLimit);
  char msg[640];
  std::snprintf(msg, sizeof msg,
                ": physics_timestep_s: %.6g s cannot resolve the flexible belt of %s "
                "(belt.stiffness_n_per_m %.6g N/m): its mode, the %.3g kg cylinder side "
                "against the %.4g kg arm at the run's lightest pose (q3 = %.4g m, q4 = %.4g "
                "rad), is at %.4g Hz, omega h = %.3g above %.2g (docs/sensitivity.md, \"The "
                "belt's compliance\"); it needs physics_timestep_s <= %.4g s, e.g. %.6g s "
                "(control_period_s / %.0f)",
                h_s, spec.robot_file.string().c_str(), spec.belt.stiffness_n_per_m, cylinder_kg,
                arm_kg, q3_m, q4_rad, omega_rad_s / (2.0 * M_PI), omega_rad_s * h_s,
                kBeltOmegaStepLimit, kBeltOmegaStepLimit / omega_rad_s,
                spec.control_period_s / steps, steps);
  throw InputError(spec.file.string() + msg);
}

}  // namespace

void CheckAgainstModel(const ExperimentSpec& spec, const mjModel* m) {
  const ArmLayout layout = ReadArmLayout(m, spec.model_file.string());
  CheckStrokeAgainstModel(spec, m, layout);
  CheckTrajectoryRanges(spec, m, layout);
  CheckMassCase(spec, m, layout);
  CheckBeltTimestep(spec, m, layout);
}

}  // namespace pneumarm::sim
