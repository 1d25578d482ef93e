#pragma once
// The checks of an experiment that need its compiled MJCF: every trajectory within its
// joint's range in the model (joint 1: the piston's stroke), and a numeric mass case
// at a pose whose Steiner mass the model gives. Loading a spec (spec/) compiles
// nothing; this is the separate step that does.

#include <mujoco/mujoco.h>

#include "pneumarm/spec/experiment_spec.hpp"

namespace pneumarm::sim {

// throws InputError naming the experiment file, the key and the model file
void CheckAgainstModel(const spec::ExperimentSpec& spec, const mjModel* m);

}  // namespace pneumarm::sim
