#include "pneumarm/sim/end_stop.hpp"

#include <vector>

namespace pneumarm::sim {
namespace {

bool IsStopRow(const mjData* d, int row, int joint) {
  return d->efc_type[row] == mjCNSTR_LIMIT_JOINT && d->efc_id[row] == joint;
}

}  // namespace

void ConfigureEndStops(mjModel* m, int joint, double gear_m) {
  m->jnt_margin[joint] = kEndStopReach_m / gear_m;
  mjtNum* solimp = m->jnt_solimp + mjNIMP * joint;
  solimp[0] = kEndStopImpedance;
  solimp[1] = kEndStopImpedance;
}

void HoldEndStops(const mjModel* m, mjData* d, int joint) {
  const double dt = m->opt.timestep;
  for (int i = 0; i < d->nefc; ++i) {
    if (!IsStopRow(d, i, joint)) continue;
    d->efc_aref[i] = -(d->efc_pos[i] + dt * d->efc_vel[i]) / (dt * dt);
  }
}

double EndStopForce_n(const mjModel* m, const mjData* d, int joint, double gear_m) {
  // the stop rows' forces alone, through the constraint Jacobian onto the joint's dof
  std::vector<mjtNum> force(static_cast<size_t>(d->nefc), 0.0);
  for (int i = 0; i < d->nefc; ++i) {
    if (IsStopRow(d, i, joint)) force[i] = d->efc_force[i];
  }
  std::vector<mjtNum> generalised(static_cast<size_t>(m->nv), 0.0);
  // (mj_mulJacTVec only reads mjData; MuJoCo 2.2.2 declares it non-const)
  if (d->nefc > 0) mj_mulJacTVec(m, const_cast<mjData*>(d), generalised.data(), force.data());
  return generalised[m->jnt_dofadr[joint]] / gear_m;
}

}  // namespace pneumarm::sim
