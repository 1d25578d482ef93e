#include "pneumarm/sim/linearization.hpp"

#include <Eigen/Dense>
#include <algorithm>
#include <cmath>
#include <complex>
#include <memory>
#include <sstream>
#include <vector>

#include "pneumarm/input_error.hpp"
#include "pneumarm/sim/model.hpp"
#include "pneumarm/sim/pneumatic_actuator.hpp"

namespace pneumarm::sim {
namespace {

// owns the edited copy of the model
struct ModelDeleter {
  void operator()(mjModel* m) const { mj_deleteModel(m); }
};

using Matrix = Eigen::Matrix<double, Eigen::Dynamic, Eigen::Dynamic, Eigen::RowMajor>;
using Complex = std::complex<double>;

// central differences of one mj_step from d, on two scratch copies of it (an mjData
// is megabytes: allocated once, not per column)
class StepDifferences {
 public:
  StepDifferences(const mjModel* m, const mjData* d) : m_(m), d_(d), plus_(m), minus_(m) {}

  // the state change per unit of what `perturb` adds (called with +eps and -eps), in
  // tangent coordinates x = (dq, dqdot, act)
  template <typename Perturb>
  Eigen::VectorXd Column(double eps, Perturb perturb) {
    mjData* plus = plus_.get();
    mjData* minus = minus_.get();
    mj_copyData(plus, m_, d_);
    mj_copyData(minus, m_, d_);
    perturb(plus, eps);
    perturb(minus, -eps);
    mj_step(m_, plus);
    mj_step(m_, minus);
    Eigen::VectorXd column(2 * m_->nv + m_->na);
    mj_differentiatePos(m_, column.data(), 1.0, minus->qpos, plus->qpos);
    for (int i = 0; i < m_->nv; ++i) column(m_->nv + i) = plus->qvel[i] - minus->qvel[i];
    for (int i = 0; i < m_->na; ++i) column(2 * m_->nv + i) = plus->act[i] - minus->act[i];
    return column / (2.0 * eps);
  }

  // x+ = A x with a step size per state: mjd_transitionFD's single absolute eps cannot
  // suit both 1e-6 m positions and 4e5 Pa pressures
  Matrix Transition() {
    const int nv = m_->nv;
    Matrix a(2 * nv + m_->na, 2 * nv + m_->na);
    std::vector<mjtNum> dq(nv);
    for (int j = 0; j < nv; ++j) {
      a.col(j) = Column(1e-6, [&](mjData* x, double e) {
        std::fill(dq.begin(), dq.end(), 0.0);
        dq[j] = 1.0;
        mj_integratePos(m_, x->qpos, dq.data(), e);
      });
      a.col(nv + j) = Column(1e-6, [&](mjData* x, double e) { x->qvel[j] += e; });
    }
    for (int j = 0; j < m_->na; ++j) {
      const double eps = 1e-6 * std::max(1.0, std::fabs(d_->act[j]));
      a.col(2 * nv + j) = Column(eps, [&](mjData* x, double e) { x->act[j] += e; });
    }
    return a;
  }

 private:
  const mjModel* m_;
  const mjData* d_;
  Data plus_;
  Data minus_;
};

// G(jw) = c (z I - A)^-1 b of the sampled system, z = exp(jw dt), with the zero-order
// hold's half-step delay taken out
class FrequencyResponse {
 public:
  FrequencyResponse(const Matrix& a, const Eigen::RowVectorXd& c, double dt)
      : a_(a.cast<Complex>()), c_(c.cast<Complex>()), dt_(dt) {}

  Complex At(double w, const Eigen::VectorXd& b) const {
    const Complex z = std::exp(Complex(0.0, w * dt_));
    const Eigen::MatrixXcd zi = z * Eigen::MatrixXcd::Identity(a_.rows(), a_.cols()) - a_;
    const Eigen::VectorXcd x = zi.partialPivLu().solve(b.cast<Complex>());
    return (c_ * x)(0) * std::exp(Complex(0.0, 0.5 * w * dt_));
  }

 private:
  Eigen::MatrixXcd a_;
  Eigen::RowVectorXcd c_;
  double dt_;
};

// resets to the keyframe with the smallest M[dof, dof] (qpos0 if none is lighter), so
// that any mass above the arm's own lightest one can be set through the armature
void ResetToLightestPose(const mjModel* m, mjData* d, int dof) {
  mj_resetData(m, d);
  mj_forward(m, d);
  double lightest = d->qM[m->dof_Madr[dof]];
  int best = -1;
  for (int k = 0; k < m->nkey; ++k) {
    mj_resetDataKeyframe(m, d, k);
    mj_forward(m, d);
    if (d->qM[m->dof_Madr[dof]] < lightest) {
      lightest = d->qM[m->dof_Madr[dof]];
      best = k;
    }
  }
  if (best < 0) {
    mj_resetData(m, d);
  } else {
    mj_resetDataKeyframe(m, d, best);
  }
}

// sets joint 1's armature so that M[0,0] / gear^2 = mass_kg at the current qpos
void SetEquivalentMass(mjModel* m, mjData* d, int dof, double gear, double mass_kg) {
  mj_forward(m, d);
  const double current_kg = d->qM[m->dof_Madr[dof]] / (gear * gear);
  const double armature = m->dof_armature[dof] + (mass_kg - current_kg) * gear * gear;
  if (armature < 0.0) {
    std::ostringstream text;
    text << "linearize: equivalent mass " << mass_kg
         << " kg is below the arm's own equivalent mass of "
         << current_kg - m->dof_armature[dof] / (gear * gear) << " kg without armature";
    throw InputError(text.str());
  }
  m->dof_armature[dof] = armature;
  mj_forward(m, d);
}

}  // namespace

pneumatics::ActuatorParams IdealisedParams(const pneumatics::ActuatorParams& p) {
  pneumatics::ActuatorParams q = p;
  q.valve.flow_model = pneumatics::ValveFlowModel::kLinear;
  q.valve.dead_zone_fraction = 0.0;
  q.valve.dead_zone_negative_fraction = 0.0;
  q.valve.leak_conductance_supply_m3_per_s_pa = 0.0;
  q.valve.leak_conductance_exhaust_m3_per_s_pa = 0.0;
  q.valve.spool_order = 1;
  q.valve.spool_bandwidth_hz = 50.0 * pneumatics::ValveParams{}.spool_bandwidth_hz;
  q.cylinder.dead_volume_a_m3 = 1e-6 * p.cylinder.swept_volume_m3;
  q.cylinder.dead_volume_b_m3 = 1e-6 * p.cylinder.swept_volume_m3;
  q.friction.model = pneumatics::FrictionModel::kViscous;
  return q;
}

Linearization LinearizePiston(const mjModel* source, const LinearizationOptions& options) {
  if (!(options.mass_kg > 0.0))
    throw InputError("linearize: expected a positive equivalent mass in kg");
  const pneumatics::ActuatorParams params = ReadPneumaticParams(source);
  EnsurePneumaticCallbacks();  // the piston force comes from them
  std::unique_ptr<mjModel, ModelDeleter> model(mj_copyModel(nullptr, source));
  mjModel* m = model.get();
  const Data data(m);
  mjData* d = data.get();
  const int cyl = mj_name2id(m, mjOBJ_ACTUATOR, "cylinder");
  const int joint = m->actuator_trnid[2 * cyl];
  const int dof = m->jnt_dofadr[joint];
  const double gear = m->actuator_gear[6 * cyl];

  // operating point: mid-stroke, at rest, the other joints where the lightest keyframe
  // (or qpos0) puts them and held there by their servos, chambers at P0
  ResetToLightestPose(m, d, dof);
  d->qpos[m->jnt_qposadr[joint]] = 0.0;
  SetEquivalentMass(m, d, dof, gear, options.mass_kg);
  pneumatics::ActuatorState state = pneumatics::InitialState(params);
  state.spool = pneumatics::SpoolReference(params.valve, options.command_v);
  SetPneumaticState(m, d, state);
  d->ctrl[cyl] = options.command_v;
  mj_forward(m, d);

  // one-step linearisation x+ = A x + b u, x = (dq, dqdot, act), and the column of a
  // generalised force on joint 1 (the mechanical path, which fixes a1 and a2 even
  // where the valve input has no effect, e.g. inside the dead zone)
  const int n = 2 * m->nv + m->na;
  StepDifferences diff(m, d);
  const Matrix a = diff.Transition();
  const Eigen::VectorXd bu = diff.Column(1e-6, [&](mjData* x, double e) { x->ctrl[cyl] += e; });
  const Eigen::VectorXd bf =
      diff.Column(1e-3, [&](mjData* x, double e) { x->qfrc_applied[dof] += e; });
  Eigen::RowVectorXd c = Eigen::RowVectorXd::Zero(n);
  c(dof) = gear;

  const control::LinearModel eq5 = control::Eq5(Eq5Params(params), options.mass_kg);
  const double w0 = std::sqrt(eq5.a1);
  const FrequencyResponse resp(a, c, m->opt.timestep);
  const int k = options.frequencies;
  std::vector<Complex> s(k);
  std::vector<Complex> gu(k);
  std::vector<Complex> gf(k);
  for (int i = 0; i < k; ++i) {
    const double w = options.band_low_factor * w0 *
                     std::pow(options.band_high_factor / options.band_low_factor,
                              k > 1 ? double(i) / (k - 1) : 0.0);
    s[i] = Complex(0.0, w);
    gu[i] = resp.At(w, bu);
    gf[i] = resp.At(w, bf);
  }

  // force path y/F = g / (s^2 + a2 s + a1): g - a2 (s G) - a1 G = s^2 G, scaled
  Eigen::MatrixXd lhs(2 * k, 3);
  Eigen::VectorXd rhs(2 * k);
  for (int i = 0; i < k; ++i) {
    const double scale = 1.0 / std::abs(s[i] * s[i] * gf[i]);
    const Complex c2 = -s[i] * gf[i] * scale;
    const Complex c1 = -gf[i] * scale;
    const Complex r = s[i] * s[i] * gf[i] * scale;
    lhs.row(2 * i) << scale, c2.real(), c1.real();
    lhs.row(2 * i + 1) << 0.0, c2.imag(), c1.imag();
    rhs(2 * i) = r.real();
    rhs(2 * i + 1) = r.imag();
  }
  const Eigen::Vector3d f = lhs.colPivHouseholderQr().solve(rhs);
  Linearization out;
  out.identified.a2 = f(1);
  out.identified.a1 = f(2);
  // valve path: b0 = G (s^3 + a2 s^2 + a1 s), averaged over the band
  double b0 = 0.0;
  for (int i = 0; i < k; ++i) {
    const Complex den = s[i] * (s[i] * s[i] + out.identified.a2 * s[i] + out.identified.a1);
    b0 += (gu[i] * den).real() / k;
  }
  out.identified.b0 = b0;
  out.eq5 = eq5;
  out.band_low_rad_per_s = options.band_low_factor * w0;
  out.band_high_rad_per_s = options.band_high_factor * w0;
  // how well the fitted eq. 4 structure reproduces both responses
  double sum = 0.0;
  int terms = 0;
  for (int i = 0; i < k; ++i) {
    const Complex quad = s[i] * s[i] + out.identified.a2 * s[i] + out.identified.a1;
    sum += std::norm((f(0) / quad - gf[i]) / gf[i]);
    ++terms;
    if (std::abs(gu[i]) > 0.0) {
      sum += std::norm((out.identified.b0 / (s[i] * quad) - gu[i]) / gu[i]);
      ++terms;
    }
  }
  out.fit_relative_residual = std::sqrt(sum / terms);
  return out;
}

}  // namespace pneumarm::sim
