#include "pneumarm/identify/fit_uncertainty.hpp"

#include <algorithm>
#include <cmath>
#include <limits>
#include <map>
#include <stdexcept>

namespace pneumarm::identify {
namespace {

// the pseudo-inverse of a symmetric positive semi-definite matrix, eigenvalues below
// `floor` left out (directions the matrix does not see)
Eigen::MatrixXd PseudoInverse(const Eigen::MatrixXd& a, double floor) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(0.5 * (a + a.transpose()));
  const Eigen::VectorXd& l = eig.eigenvalues();
  Eigen::VectorXd inv = Eigen::VectorXd::Zero(l.size());
  for (Eigen::Index i = 0; i < l.size(); ++i) {
    if (l(i) > floor) inv(i) = 1.0 / l(i);
  }
  return eig.eigenvectors() * inv.asDiagonal() * eig.eigenvectors().transpose();
}

// eigenvalues below this share of the whole information's largest are directions a
// part (or the data less one cluster) does not see [-]
constexpr double kRelativeFloor = 1e-10;

double FloorOf(const Eigen::MatrixXd& information) {
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(information, Eigen::EigenvaluesOnly);
  const double largest = eig.eigenvalues().size() > 0 ? eig.eigenvalues().maxCoeff() : 0.0;
  return kRelativeFloor * std::max(largest, 0.0);
}

// the covariance of a sum of per-cluster terms from their scatter about each group's
// mean, n/(n-1) per group (a group of one cluster gives nothing)
Eigen::MatrixXd GroupedScatter(const std::vector<Eigen::VectorXd>& terms,
                               const std::vector<int>& group) {
  const Eigen::Index q = terms.empty() ? 0 : terms.front().size();
  std::map<int, std::vector<std::size_t>> members;
  for (std::size_t s = 0; s < terms.size(); ++s) members[group[s]].push_back(s);
  Eigen::MatrixXd v = Eigen::MatrixXd::Zero(q, q);
  for (const auto& [g, list] : members) {
    if (list.size() < 2) continue;
    Eigen::VectorXd mean = Eigen::VectorXd::Zero(q);
    for (std::size_t s : list) mean += terms[s];
    mean /= static_cast<double>(list.size());
    Eigen::MatrixXd part = Eigen::MatrixXd::Zero(q, q);
    for (std::size_t s : list) part += (terms[s] - mean) * (terms[s] - mean).transpose();
    const double n = static_cast<double>(list.size());
    v += n / (n - 1.0) * part;
  }
  return v;
}

SplitMismatch MismatchOf(const DataSplit& split, double floor) {
  const std::size_t clusters = split.first.size();
  const Eigen::Index q = clusters > 0 ? split.first.front().information.rows() : 0;
  Eigen::MatrixXd h1 = Eigen::MatrixXd::Zero(q, q), h2 = h1;
  for (std::size_t s = 0; s < clusters; ++s) {
    h1 += split.first[s].information;
    h2 += split.second[s].information;
  }
  const Eigen::MatrixXd p1 = PseudoInverse(h1, floor), p2 = PseudoInverse(h2, floor);
  // each cluster's term of the contrast theta_1 - theta_2 = -H_1^-1 g_1 + H_2^-1 g_2
  // (the full estimate's own error cancels in it to first order)
  std::vector<Eigen::VectorXd> terms(clusters);
  Eigen::VectorXd contrast = Eigen::VectorXd::Zero(q);
  for (std::size_t s = 0; s < clusters; ++s) {
    terms[s] = -p1 * split.first[s].score + p2 * split.second[s].score;
    contrast += terms[s];
  }
  const Eigen::MatrixXd noise = GroupedScatter(terms, split.group);
  // the full estimate lies between the parts, their information-weighted mean: its
  // distance to the first is W_2 D, to the second -W_1 D, W_k = (H_1 + H_2)^-1 H_k. The
  // mismatch variance is that of the two parts' estimates about it, each weighted by its
  // share of the information on the parameter (W_k's diagonal, the weights the fit
  // itself gives them): pi_1 d_1^2 + pi_2 d_2^2, pi_1 pi_2 D^2 for one parameter; a
  // part that hardly sees a parameter moves it little, however far its own estimate lies
  const Eigen::MatrixXd p12 = PseudoInverse(h1 + h2, floor);
  const Eigen::MatrixXd w1 = p12 * h1, w2 = p12 * h2;
  const double k2 = kMismatchNoiseMultiple * kMismatchNoiseMultiple;
  SplitMismatch out;
  out.name = split.name;
  out.contrast = contrast;
  out.contrast_noise = noise.diagonal().cwiseMax(0.0).cwiseSqrt();
  out.variance = Eigen::VectorXd::Zero(q);
  // the distance to the first part, W_2 D, weighted by the first's share W_1; and back
  for (const auto& [w, share] : {std::pair{&w2, &w1}, std::pair{&w1, &w2}}) {
    const Eigen::VectorXd distance = *w * contrast;
    const Eigen::VectorXd distance_noise = (*w * noise * w->transpose()).diagonal();
    for (Eigen::Index i = 0; i < q; ++i) {
      const double pi = std::clamp((*share)(i, i), 0.0, 1.0);
      out.variance(i) += pi * std::max(0.0, distance(i) * distance(i) - k2 * distance_noise(i));
    }
  }
  return out;
}

}  // namespace

ClusterScore EliminatedScore(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                             const Eigen::VectorXd& r) {
  const Eigen::MatrixXd a = jp.transpose() * jp;
  const Eigen::MatrixXd b = jp.transpose() * jb;
  const Eigen::MatrixXd c = jb.transpose() * jb;
  const Eigen::MatrixXd c_inv = PseudoInverse(c, FloorOf(c));
  ClusterScore out;
  out.information = a - b * c_inv * b.transpose();
  out.score = jp.transpose() * r - b * c_inv * (jb.transpose() * r);
  return out;
}

std::pair<ClusterScore, ClusterScore> SplitResiduals(const Eigen::MatrixXd& jp,
                                                     const Eigen::MatrixXd& jb,
                                                     const Eigen::VectorXd& r,
                                                     const std::vector<bool>& in_first) {
  Eigen::Index n1 = 0;
  for (bool b : in_first) n1 += b;
  const Eigen::Index n2 = r.size() - n1;
  Eigen::MatrixXd p1(n1, jp.cols()), b1(n1, jb.cols()), p2(n2, jp.cols()), b2(n2, jb.cols());
  Eigen::VectorXd r1(n1), r2(n2);
  for (Eigen::Index k = 0, i1 = 0, i2 = 0; k < r.size(); ++k) {
    if (in_first[static_cast<std::size_t>(k)]) {
      p1.row(i1) = jp.row(k);
      b1.row(i1) = jb.row(k);
      r1(i1++) = r(k);
    } else {
      p2.row(i2) = jp.row(k);
      b2.row(i2) = jb.row(k);
      r2(i2++) = r(k);
    }
  }
  return {EliminatedScore(p1, b1, r1), EliminatedScore(p2, b2, r2)};
}

DataSplit SplitOfClusters(const std::string& name, const std::vector<ClusterScore>& whole,
                          const std::vector<bool>& in_first) {
  DataSplit split;
  split.name = name;
  for (std::size_t s = 0; s < whole.size(); ++s) {
    ClusterScore none{Eigen::MatrixXd::Zero(whole[s].information.rows(),
                                            whole[s].information.cols()),
                      Eigen::VectorXd::Zero(whole[s].score.size())};
    split.first.push_back(in_first[s] ? whole[s] : none);
    split.second.push_back(in_first[s] ? none : whole[s]);
    split.group.push_back(in_first[s] ? 0 : 1);
  }
  return split;
}

FitUncertainty EstimateFitUncertainty(const std::vector<ClusterScore>& whole,
                                      const std::vector<DataSplit>& splits) {
  const Eigen::Index q = whole.empty() ? 0 : whole.front().information.rows();
  FitUncertainty out;
  out.sandwich = Eigen::MatrixXd::Zero(q, q);
  out.jackknife = out.sandwich;
  out.white = out.sandwich;
  out.mismatch_variance = Eigen::VectorXd::Zero(q);
  const double g = static_cast<double>(whole.size());
  if (q == 0 || whole.size() < 2) return out;
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(q, q), meat = h;
  for (const ClusterScore& c : whole) {
    h += c.information;
    meat += c.score * c.score.transpose();
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(h);
  const Eigen::MatrixXd hinv = solver.pseudoInverse();
  out.white = hinv;
  out.sandwich = g / (g - 1.0) * hinv * meat * hinv;
  // one Gauss-Newton step from the optimum without cluster s: the others' score there
  // is -g_s, their information H - H_s
  const double floor = FloorOf(h);
  std::vector<Eigen::VectorXd> deleted(whole.size());
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(q);
  for (std::size_t s = 0; s < whole.size(); ++s) {
    deleted[s] = PseudoInverse(h - whole[s].information, floor) * whole[s].score;
    mean += deleted[s];
  }
  mean /= g;
  for (const Eigen::VectorXd& d : deleted) {
    out.jackknife += (g - 1.0) / g * (d - mean) * (d - mean).transpose();
  }
  for (const DataSplit& split : splits) {
    out.splits.push_back(MismatchOf(split, floor));
    out.mismatch_variance = out.mismatch_variance.cwiseMax(out.splits.back().variance);
  }
  return out;
}

HeldStepScore HeldStepScoreOf(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                              const Eigen::VectorXd& r, const Eigen::VectorXd& d) {
  HeldStepScore out;
  out.cross = EliminatedScore(jp, jb, d).score;
  // d as the one column of a parameter: its information and score, the starts eliminated
  const ClusterScore own = EliminatedScore(d, jb, r);
  out.information = own.information(0, 0);
  out.score = own.score(0);
  return out;
}

std::vector<HeldConstantPart> EstimateHeldParts(
    const std::vector<ClusterScore>& whole,
    const std::vector<std::vector<HeldStepScore>>& step_scores,
    const std::vector<std::pair<double, double>>& range_in_steps, double residual_variance) {
  const Eigen::Index q = whole.empty() ? 0 : whole.front().information.rows();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(q, q);
  Eigen::VectorXd g_r = Eigen::VectorXd::Zero(q);  // the free parameters' score (0 at the optimum)
  for (const ClusterScore& c : whole) {
    h += c.information;
    g_r += c.score;
  }
  const Eigen::CompleteOrthogonalDecomposition<Eigen::MatrixXd> solver(h);
  std::vector<HeldConstantPart> out;
  for (std::size_t k = 0; k < step_scores.size(); ++k) {
    Eigen::VectorXd g = Eigen::VectorXd::Zero(q);
    double information = 0.0, score = 0.0;
    for (const HeldStepScore& s : step_scores[k]) {
      if (s.cross.size() != q) continue;
      g += s.cross;
      information += s.information;
      score += s.score;
    }
    HeldConstantPart part;
    part.shift = q > 0 ? Eigen::VectorXd(-solver.solve(g)) : g;
    // the free parameters eliminated: what of d they cannot absorb, and d's score; a
    // remainder within rounding of d'd is a step the data do not see apart from them
    const double raw = information;
    information += g.dot(part.shift);
    score += part.shift.dot(g_r);
    if (information > 1e-12 * raw && residual_variance > 0.0) {
      part.data_step = -score / information;
      part.data_variance = residual_variance / information;
      // a normal prior of mean 0 and variance 1 (in steps) and the data
      part.variance = part.data_variance / (1.0 + part.data_variance);
      part.mean = part.data_step / (1.0 + part.data_variance);
    } else {
      part.data_variance = std::numeric_limits<double>::infinity();
    }
    if (k < range_in_steps.size()) {
      const auto [a, b] = range_in_steps[k];
      part.mean = std::clamp(part.mean, std::min(a, b), std::max(a, b));
    }
    out.push_back(std::move(part));
  }
  return out;
}

double HeldStdErrorOf(const HeldConstantPart& part, const Eigen::VectorXd& w) {
  if (part.shift.size() != w.size()) return 0.0;
  return std::sqrt(part.mean * part.mean + part.variance) * std::abs(w.dot(part.shift));
}

double HeldVarianceOf(const std::vector<HeldConstantPart>& parts, const Eigen::VectorXd& w) {
  double sum = 0.0;
  for (const HeldConstantPart& p : parts) {
    const double sd = HeldStdErrorOf(p, w);
    sum += sd * sd;
  }
  return sum;
}

IntervalParts IntervalPartsOf(const Eigen::VectorXd& w, const FitUncertainty& u,
                              const std::vector<int>& free, const MinimaSpread& minima,
                              const std::vector<HeldConstantPart>& held,
                              const std::vector<std::string>& held_keys,
                              const IntervalSums& sums) {
  if (held_keys.size() != held.size()) {
    throw std::invalid_argument("IntervalPartsOf: " + std::to_string(held_keys.size()) +
                                " keys for " + std::to_string(held.size()) + " held constants");
  }
  const Eigen::Index n = w.size();
  const int q = static_cast<int>(free.size());
  IntervalParts p;
  if (u.sandwich.rows() == q) {
    // u put back among the n parameters, the held ones' zero: w' C w and the mismatch's
    // sums run over all n in w's order
    const auto all = [&](const Eigen::MatrixXd& c) {
      Eigen::MatrixXd out = Eigen::MatrixXd::Zero(n, n);
      for (int i = 0; i < q; ++i) {
        for (int j = 0; j < q; ++j) out(free[i], free[j]) = c(i, j);
      }
      return out;
    };
    const auto all_of = [&](const Eigen::VectorXd& v) {
      Eigen::VectorXd out = Eigen::VectorXd::Zero(n);
      for (int i = 0; i < q; ++i) out(free[i]) = v(i);
      return out;
    };
    const auto sd = [&](const Eigen::MatrixXd& c) {
      const double v = w.dot(c * w);
      return v > 0.0 ? std::sqrt(v) : 0.0;
    };
    const auto mismatch_sd = [&](const Eigen::VectorXd& variance) {
      double s = 0.0;
      for (Eigen::Index i = 0; i < n; ++i) {
        s += std::abs(w(i)) * std::sqrt(std::max(variance(i), 0.0));
      }
      return s;
    };
    p.sandwich = sd(all(u.sandwich));
    p.jackknife = sd(all(u.jackknife));
    p.robust = std::max(p.sandwich, p.jackknife);
    p.mismatch = mismatch_sd(all_of(u.mismatch_variance));
    Eigen::VectorXd w_free(q);
    for (int i = 0; i < q; ++i) w_free(i) = w(free[i]);
    for (const SplitMismatch& m : u.splits) {
      IntervalParts::Split sp;
      sp.name = m.name;
      sp.mismatch = mismatch_sd(all_of(m.variance));
      if (sums.contrast_term_by_term) {
        for (int i = 0; i < q; ++i) {
          sp.contrast += w_free(i) * m.contrast(i);
          sp.contrast_noise += std::abs(w_free(i)) * m.contrast_noise(i);
        }
      } else {
        sp.contrast = w_free.dot(m.contrast);
        sp.contrast_noise = w_free.cwiseAbs().dot(m.contrast_noise);
      }
      p.splits.push_back(sp);
    }
  }
  p.minima = std::sqrt(std::max(MinimaVarianceOf(minima, w), 0.0));
  for (std::size_t c = 0; c < held.size(); ++c) {
    p.held_by_constant.push_back({held_keys[c], HeldStdErrorOf(held[c], w)});
  }
  p.held = std::sqrt(std::max(HeldVarianceOf(held, w), 0.0));
  p.total = sums.total_by_hypot
                ? std::hypot(std::hypot(p.robust, p.mismatch), std::hypot(p.minima, p.held))
                : std::sqrt(p.robust * p.robust + p.mismatch * p.mismatch +
                            p.minima * p.minima + p.held * p.held);
  p.mismatch_dominates = p.mismatch > p.robust;
  return p;
}

double GaussNewtonStepLength(const std::vector<ClusterScore>& clusters,
                             double noise_variance_per_residual) {
  if (clusters.empty() || !(noise_variance_per_residual > 0.0)) return 0.0;
  const Eigen::Index q = clusters.front().information.rows();
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(q, q);
  Eigen::VectorXd g = Eigen::VectorXd::Zero(q);
  for (const ClusterScore& c : clusters) {
    h += c.information;
    g += c.score;
  }
  const double quadratic = g.dot(PseudoInverse(h, FloorOf(h)) * g);
  return std::sqrt(std::max(quadratic, 0.0) / noise_variance_per_residual);
}

ClusterStartStep StartStepOf(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                             const Eigen::VectorXd& r) {
  const Eigen::MatrixXd c = jb.transpose() * jb;
  const Eigen::MatrixXd c_inv = PseudoInverse(c, FloorOf(c));
  return {c_inv * (jb.transpose() * jp), c_inv * (jb.transpose() * r)};
}

double MinimaCostTolerance(double noise_variance_per_residual) {
  return 2.0 * kMinimaNoiseMultiple * kMinimaNoiseMultiple *
         std::max(noise_variance_per_residual, 0.0);
}

MinimaSpread EstimateMinimaSpread(const std::vector<FitMinimum>& minima, double tolerance) {
  MinimaSpread out;
  out.nearest_outside = std::numeric_limits<double>::infinity();
  for (std::size_t k = 0; k < minima.size(); ++k) {
    if (std::isfinite(minima[k].cost) &&
        (out.least < 0 || minima[k].cost < minima[static_cast<std::size_t>(out.least)].cost)) {
      out.least = static_cast<int>(k);
    }
  }
  if (out.least < 0) return out;
  const FitMinimum& best = minima[static_cast<std::size_t>(out.least)];
  out.variance = Eigen::VectorXd::Zero(best.theta.size());
  for (const FitMinimum& m : minima) {
    if (!std::isfinite(m.cost) || m.theta.size() != best.theta.size()) continue;
    const double gap = m.cost - best.cost;
    if (gap <= tolerance) {
      out.deviations.push_back(m.theta - best.theta);
      out.variance += out.deviations.back().cwiseAbs2();
      ++out.within;
    } else {
      out.nearest_outside =
          std::min(out.nearest_outside, tolerance > 0.0 ? gap / tolerance
                                                        : std::numeric_limits<double>::infinity());
    }
  }
  out.variance /= static_cast<double>(out.within);
  return out;
}

double MinimaVarianceOf(const MinimaSpread& spread, const Eigen::VectorXd& w) {
  double sum = 0.0;
  for (const Eigen::VectorXd& d : spread.deviations) {
    if (d.size() == w.size()) sum += w.dot(d) * w.dot(d);
  }
  return spread.deviations.empty() ? 0.0 : sum / static_cast<double>(spread.deviations.size());
}

}  // namespace pneumarm::identify
