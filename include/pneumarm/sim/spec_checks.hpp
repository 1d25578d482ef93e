#pragma once
// The checks of an experiment that need its compiled MJCF: every trajectory within its
// joint's range in the model (joint 1: the piston's stroke), and a numeric mass case
// at a pose whose Steiner mass the model gives, and a flexible belt's mode resolved by
// the physics step (omega h <= kBeltOmegaStepLimit at the run's lightest pose). Loading a spec (spec/) compiles
// nothing; this is the separate step that does.

#include <mujoco/mujoco.h>

#include "pneumarm/spec/experiment_spec.hpp"

namespace pneumarm::sim {

// the largest omega h of a flexible belt's mode a run accepts: MuJoCo's semi-implicit
// Euler keeps an undamped mode stable up to 2, but the belt's figures converged only up
// to 0.45 (docs/sensitivity.md, "The belt's compliance": the datasheet mode at 0.45 ms,
// omega h 0.44, converged; at 0.9 ms, 0.88, it did not)
inline constexpr double kBeltOmegaStepLimit = 0.45;

// throws InputError naming the experiment file, the key and the model file
void CheckAgainstModel(const spec::ExperimentSpec& spec, const mjModel* m);

}  // namespace pneumarm::sim
