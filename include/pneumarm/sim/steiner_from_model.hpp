#pragma once
// The Steiner model's parameters read from the compiled MJCF, so that masses and
// inertias have one source of truth: the model. Subsets of eq. 3: bodies moved by
// joint 1 only (subset 1), by joint 3 but not joint 4 (subset 2: the body
// `wrist_drive` is the joint-4 actuator, m_E3, the rest the joint-3 actuator, m_E2),
// and by joint 4 (subset 3, the wrist, with joint 5 and the fingers at zero).

#include <mujoco/mujoco.h>

#include <string>

#include "pneumarm/inertia/steiner_model.hpp"
#include "pneumarm/sim/arm_layout.hpp"

namespace pneumarm::sim {

// throws InputError naming `origin` if joint 3 is not a horizontal slide or joint 4 not
// a hinge normal to it and to the vertical
inertia::SteinerParams SteinerParamsFromModel(const mjModel* m, const ArmLayout& layout,
                                              const std::string& origin);

}  // namespace pneumarm::sim
