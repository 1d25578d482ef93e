// The intervals' parts on least-squares problems whose answer is known in closed form: a
// line fitted to clustered data, each cluster with its own offset (the piston fit's
// segments with their start parameters). The jackknife's one Gauss-Newton step is the
// exact delete-one-cluster refit of a linear model; two channels that see the same line
// with a bias between them (a model error every cluster shares) leave the cluster-robust
// interval narrow around a wrong value, and the channel split's mismatch part holds the
// truth; a model that describes its data keeps its intervals nearly as narrow as the
// sandwich's.

#include "pneumarm/identify/fit_uncertainty.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <random>
#include <stdexcept>
#include <string>
#include <vector>

#include <unsupported/Eigen/Polynomials>

namespace pneumarm::identify {
namespace {

// rows of one cluster: y = theta0 + theta1 x + offset z + bias (channel B only) + noise,
// the offset a start error that decays along the cluster, z = exp(-k / 3) at its row k
struct Cluster {
  std::vector<double> x, z, y;
  std::vector<int> channel;  // 0: channel A, 1: channel B
};

// clusters of `rows` rows per channel, x spread over [-1, 1] with a random shift per
// cluster; each cluster a random offset (its start parameter)
std::vector<Cluster> MakeClusters(int clusters, int rows, double bias, double noise,
                                  std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  std::vector<Cluster> out(clusters);
  for (Cluster& c : out) {
    const double offset = n(rng), shift = 0.3 * n(rng);
    for (int ch = 0; ch < 2; ++ch) {
      for (int k = 0; k < rows; ++k) {
        const double x = shift - 1.0 + 2.0 * k / (rows - 1.0);
        const double z = std::exp(-k / 3.0);
        c.x.push_back(x);
        c.z.push_back(z);
        c.y.push_back(1.0 + 2.0 * x + offset * z + (ch == 1 ? bias : 0.0) + noise * n(rng));
        c.channel.push_back(ch);
      }
    }
  }
  return out;
}

// the joint least-squares fit of theta (2) and each cluster's offset, without the bias
Eigen::VectorXd JointFit(const std::vector<Cluster>& cs, std::vector<double>* offsets) {
  int m = 0;
  for (const Cluster& c : cs) m += static_cast<int>(c.x.size());
  const int g = static_cast<int>(cs.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, 2 + g);
  Eigen::VectorXd b(m);
  int row = 0;
  for (int s = 0; s < g; ++s) {
    for (std::size_t k = 0; k < cs[s].x.size(); ++k, ++row) {
      a(row, 0) = 1.0;
      a(row, 1) = cs[s].x[k];
      a(row, 2 + s) = cs[s].z[k];
      b(row) = cs[s].y[k];
    }
  }
  const Eigen::VectorXd sol = a.colPivHouseholderQr().solve(b);
  if (offsets != nullptr) {
    offsets->assign(g, 0.0);
    for (int s = 0; s < g; ++s) (*offsets)[s] = sol(2 + s);
  }
  return sol.head(2);
}

// the cluster's score and information at (theta, offset), of the rows of `channel`
// (-1: all rows), the offset eliminated
ClusterScore ScoreOf(const Cluster& c, const Eigen::VectorXd& theta, double offset, int channel) {
  std::vector<int> rows;
  for (std::size_t k = 0; k < c.x.size(); ++k) {
    if (channel < 0 || c.channel[k] == channel) rows.push_back(static_cast<int>(k));
  }
  const int m = static_cast<int>(rows.size());
  Eigen::MatrixXd jp(m, 2), jb(m, 1);
  Eigen::VectorXd r(m);
  for (int i = 0; i < m; ++i) {
    const int k = rows[i];
    jp(i, 0) = 1.0;
    jp(i, 1) = c.x[k];
    jb(i, 0) = c.z[k];
    r(i) = theta(0) + theta(1) * c.x[k] + offset * c.z[k] - c.y[k];
  }
  return EliminatedScore(jp, jb, r);
}

struct Fitted {
  Eigen::VectorXd theta;
  FitUncertainty u;
};

Fitted FitAndEstimate(const std::vector<Cluster>& cs) {
  std::vector<double> offsets;
  Fitted f;
  f.theta = JointFit(cs, &offsets);
  std::vector<ClusterScore> whole;
  DataSplit channels{"channels", {}, {}, {}};
  std::vector<bool> early;
  for (std::size_t s = 0; s < cs.size(); ++s) {
    whole.push_back(ScoreOf(cs[s], f.theta, offsets[s], -1));
    channels.first.push_back(ScoreOf(cs[s], f.theta, offsets[s], 0));
    channels.second.push_back(ScoreOf(cs[s], f.theta, offsets[s], 1));
    channels.group.push_back(0);
    early.push_back(2 * s < cs.size());
  }
  f.u = EstimateFitUncertainty(whole, {channels, SplitOfClusters("halves", whole, early)});
  return f;
}

TEST(FitUncertainty, TheJackknifeIsTheDeleteOneClusterRefitOfALinearModel) {
  std::mt19937_64 rng(7);
  const std::vector<Cluster> cs = MakeClusters(8, 15, 0.0, 0.2, rng);
  const Fitted f = FitAndEstimate(cs);
  // at the optimum the clusters' eliminated scores sum to zero
  Eigen::VectorXd sum = Eigen::VectorXd::Zero(2);
  std::vector<double> offsets;
  JointFit(cs, &offsets);
  for (std::size_t s = 0; s < cs.size(); ++s) sum += ScoreOf(cs[s], f.theta, offsets[s], -1).score;
  EXPECT_LT(sum.norm(), 1e-9);
  // a split of a cluster's rows by channel: each part's score as that channel's rows alone
  // give it
  {
    const Cluster& c = cs[0];
    const int m = static_cast<int>(c.x.size());
    Eigen::MatrixXd jp(m, 2), jb(m, 1);
    Eigen::VectorXd r(m);
    std::vector<bool> first(m);
    for (int k = 0; k < m; ++k) {
      jp(k, 0) = 1.0;
      jp(k, 1) = c.x[k];
      jb(k, 0) = c.z[k];
      r(k) = f.theta(0) + f.theta(1) * c.x[k] + offsets[0] * c.z[k] - c.y[k];
      first[k] = c.channel[k] == 0;
    }
    const auto [a, b] = SplitResiduals(jp, jb, r, first);
    const ClusterScore ca = ScoreOf(c, f.theta, offsets[0], 0), cb = ScoreOf(c, f.theta, offsets[0], 1);
    EXPECT_LT((a.information - ca.information).norm(), 1e-12 * ca.information.norm());
    EXPECT_LT((b.score - cb.score).norm(), 1e-12 * (1.0 + cb.score.norm()));
  }
  // the jackknife by refits: each cluster left out, the rest fitted anew
  std::vector<Eigen::VectorXd> refits;
  Eigen::VectorXd mean = Eigen::VectorXd::Zero(2);
  for (std::size_t s = 0; s < cs.size(); ++s) {
    std::vector<Cluster> rest = cs;
    rest.erase(rest.begin() + static_cast<long>(s));
    refits.push_back(JointFit(rest, nullptr));
    mean += refits.back();
  }
  const double g = static_cast<double>(cs.size());
  mean /= g;
  Eigen::MatrixXd by_refits = Eigen::MatrixXd::Zero(2, 2);
  for (const Eigen::VectorXd& t : refits) by_refits += (g - 1.0) / g * (t - mean) * (t - mean).transpose();
  EXPECT_LT((f.u.jackknife - by_refits).norm(), 1e-9 * by_refits.norm()) << f.u.jackknife << "\n"
                                                                          << by_refits;
  // few clusters: the jackknife is wider than the sandwich (the leverage undone)
  EXPECT_GT(f.u.jackknife(1, 1), f.u.sandwich(1, 1));
}

// the Gauss-Newton step's length from a point off the optimum, against the joint fit's
// own solution: for a linear model the step from any parameters and offsets (the
// offsets eliminated) ends at the joint least-squares solution, so its length is that
// distance in the information's metric, sqrt(d' H d / sigma^2); at the solution it is 0
TEST(FitUncertainty, TheGaussNewtonStepLengthIsTheDistanceToTheJointFitsSolution) {
  std::mt19937_64 rng(5);
  const std::vector<Cluster> cs = MakeClusters(8, 15, 0.0, 0.2, rng);
  std::vector<double> offsets;
  const Eigen::VectorXd best = JointFit(cs, &offsets);
  const double sigma2 = 0.04;
  const auto length_at = [&](const Eigen::VectorXd& theta, double offset_shift) {
    std::vector<ClusterScore> scores;
    for (std::size_t s = 0; s < cs.size(); ++s) {
      scores.push_back(ScoreOf(cs[s], theta, offsets[s] + offset_shift, -1));
    }
    return scores;
  };
  const std::vector<ClusterScore> at_best = length_at(best, 0.0);
  EXPECT_LT(GaussNewtonStepLength(at_best, sigma2), 1e-6);
  Eigen::MatrixXd h = Eigen::MatrixXd::Zero(2, 2);
  for (const ClusterScore& c : at_best) h += c.information;
  // off the solution along the flatter and the stiffer direction, the offsets off theirs
  const Eigen::SelfAdjointEigenSolver<Eigen::MatrixXd> eig(h);
  for (int k = 0; k < 2; ++k) {
    for (double sd : {0.1, 1.0, 30.0}) {
      // sd white standard errors along eigenvector k
      const Eigen::VectorXd d =
          sd * std::sqrt(sigma2 / eig.eigenvalues()(k)) * eig.eigenvectors().col(k);
      const double length = GaussNewtonStepLength(length_at(best + d, 0.3), sigma2);
      EXPECT_NEAR(length, sd, 1e-6 * sd) << "direction " << k;
      EXPECT_NEAR(length, std::sqrt(d.dot(h * d) / sigma2), 1e-6 * sd);
    }
  }
  // a noise twice as large: half the length
  const Eigen::VectorXd d(Eigen::Vector2d(0.05, -0.02));
  EXPECT_NEAR(GaussNewtonStepLength(length_at(best + d, 0.0), 4.0 * sigma2),
              0.5 * GaussNewtonStepLength(length_at(best + d, 0.0), sigma2), 1e-9);
  EXPECT_EQ(GaussNewtonStepLength({}, sigma2), 0.0);
}

TEST(FitUncertainty, ABiasBetweenTheChannelsIsAMismatchTheSandwichCannotSee) {
  std::mt19937_64 rng(11);
  const double bias = 0.5;  // channel B reads 0.5 high, in every cluster
  const Fitted f = FitAndEstimate(MakeClusters(16, 30, bias, 0.1, rng));
  const double error = f.theta(0) - 1.0;  // the joint fit splits the bias: about bias / 2
  EXPECT_NEAR(error, 0.5 * bias, 0.05);
  const double sandwich = std::sqrt(f.u.sandwich(0, 0));
  const double mismatch = std::sqrt(f.u.mismatch_variance(0));
  EXPECT_GT(std::abs(error), 3.0 * sandwich);  // the robust interval lies
  ASSERT_EQ(f.u.splits.size(), 2u);
  EXPECT_NEAR(f.u.splits[0].contrast(0), -bias, 0.05);  // channel A alone minus B alone
  EXPECT_GT(mismatch, sandwich);                        // the mismatch part dominates
  EXPECT_LE(std::abs(error), 1.96 * std::hypot(sandwich, mismatch));
  // the slope is the same in both channels: no mismatch in it
  EXPECT_LT(std::sqrt(f.u.mismatch_variance(1)), std::sqrt(f.u.sandwich(1, 1)));
  // a split by time sees nothing of a bias every cluster shares
  EXPECT_LT(std::sqrt(f.u.splits[1].variance(0)), sandwich);
}

TEST(FitUncertainty, AModelThatDescribesItsDataKeepsItsIntervalsNarrow) {
  std::mt19937_64 rng(5);
  int held = 0, held_sandwich = 0, fits = 0;
  double widening = 0.0;
  for (int rep = 0; rep < 300; ++rep) {
    const Fitted f = FitAndEstimate(MakeClusters(12, 10, 0.0, 0.3, rng));
    for (int i = 0; i < 2; ++i) {
      const double truth = i == 0 ? 1.0 : 2.0;
      const double robust = std::sqrt(std::max(f.u.sandwich(i, i), f.u.jackknife(i, i)));
      const double total = std::hypot(robust, std::sqrt(f.u.mismatch_variance(i)));
      const double t = 2.2;  // Student t, 11 degrees of freedom
      held += std::abs(f.theta(i) - truth) <= t * total;
      held_sandwich += std::abs(f.theta(i) - truth) <= t * std::sqrt(f.u.sandwich(i, i));
      widening += total / std::sqrt(f.u.sandwich(i, i));
      ++fits;
    }
  }
  std::printf("held %d, by the sandwich %d, of %d; mean width over the sandwich's %.3f\n", held,
              held_sandwich, fits, widening / fits);
  EXPECT_GE(held, 0.93 * fits);
  EXPECT_GE(held, held_sandwich);
  EXPECT_LT(widening / fits, 1.3);
}

// a problem with two minima known in closed form: rows y = theta^2 x (channel A) and
// y = theta z (channel B, of weight `weight`), truth theta = -1, with noise. The cost
// 0.5 [sum (theta^2 x - y)^2 + sum (theta z - y)^2] is a quartic in theta: its
// stationary points are the real roots of the cubic derivative, the minima those of
// positive curvature. With weight 0 the sign of theta is unseen: two minima of equal cost
// at +-|theta|; channel B lifts the one near +1 by about 2 weight^2 sum z^2
struct TwoMinima {
  std::vector<FitMinimum> minima;  // by theta, ascending
  std::vector<double> curvature;   // the cost's second derivative at each
  double noise = 0.0;
};
TwoMinima TwoMinimaProblem(double weight, double noise, std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, noise);
  // sums of the cost 0.5 sum (theta^2 x - y)^2 + 0.5 sum (theta z - y)^2
  double sxx = 0.0, sxy = 0.0, szz = 0.0, szy = 0.0, syy = 0.0;
  for (int k = 0; k < 200; ++k) {
    const double x = 0.5 + k / 200.0, z = weight * x;
    const double ya = x + n(rng), yb = -z + n(rng);  // theta = -1
    sxx += x * x, sxy += x * ya, szz += z * z, szy += z * yb, syy += ya * ya + yb * yb;
  }
  const auto cost = [&](double t) {
    return 0.5 * (t * t * t * t * sxx - 2.0 * t * t * sxy + t * t * szz - 2.0 * t * szy + syy);
  };
  // d cost / d theta = 2 sxx theta^3 + (szz - 2 sxy) theta - szy
  Eigen::Vector4d coefficients(-szy, szz - 2.0 * sxy, 0.0, 2.0 * sxx);
  Eigen::PolynomialSolver<double, 3> solver(coefficients);
  std::vector<double> roots;
  solver.realRoots(roots);
  std::sort(roots.begin(), roots.end());
  TwoMinima out;
  out.noise = noise;
  for (double t : roots) {
    const double c2 = 6.0 * sxx * t * t + szz - 2.0 * sxy;
    if (c2 <= 0.0) continue;
    out.minima.push_back(FitMinimum{cost(t), Eigen::VectorXd::Constant(1, t)});
    out.curvature.push_back(c2);
  }
  return out;
}

TEST(FitUncertainty, TwoMinimaWithinTheNoiseWidenTheKeptOnesIntervalToTheOther) {
  std::mt19937_64 rng(3);
  const double noise = 0.05;
  const TwoMinima p = TwoMinimaProblem(0.0, noise, rng);
  ASSERT_EQ(p.minima.size(), 2u);
  // the two of equal cost at -+|theta|; the fit kept the one near +1 (found first)
  EXPECT_NEAR(p.minima[0].cost, p.minima[1].cost, 1e-9 * p.minima[0].cost);
  const std::vector<FitMinimum> found = {p.minima[1], p.minima[0]};
  const double kept = found[0].theta(0), truth = -1.0;
  // its local interval (white noise: sigma^2 / curvature) lies far from the truth
  const double local = noise / std::sqrt(p.curvature[1]);
  EXPECT_GT(std::abs(kept - truth), 100.0 * local);
  const MinimaSpread spread = EstimateMinimaSpread(found, MinimaCostTolerance(noise * noise));
  EXPECT_EQ(spread.least, 0);
  EXPECT_EQ(spread.within, 2);
  // the mean square distance of the two from the kept: (2 |theta|)^2 / 2
  EXPECT_NEAR(spread.variance(0), 2.0 * kept * kept, 1e-12);
  const double total = std::hypot(local, std::sqrt(spread.variance(0)));
  EXPECT_LE(std::abs(kept - truth), 1.96 * total);
  EXPECT_TRUE(std::isinf(spread.nearest_outside));
}

TEST(FitUncertainty, AMinimumAboveTheNoiseOfTheLeastAddsNothing) {
  const double noise = 0.05, sigma2 = noise * noise;
  const double tolerance = MinimaCostTolerance(sigma2);
  EXPECT_NEAR(tolerance, 2.0 * 1.96 * 1.96 * sigma2, 1e-15);
  // channel B's weight sets the other minimum's cost above the least: where the gap is
  // below the tolerance the two count, above it the part is zero and the least is the
  // minimum near the truth
  int within = 0, outside = 0;
  for (double weight : {0.002, 0.005, 0.01, 0.02, 0.05, 0.1}) {
    std::mt19937_64 rng(4);
    const TwoMinima p = TwoMinimaProblem(weight, noise, rng);
    ASSERT_EQ(p.minima.size(), 2u) << weight;
    const MinimaSpread spread = EstimateMinimaSpread(p.minima, tolerance);
    const double gap = std::abs(p.minima[1].cost - p.minima[0].cost);
    const int least = p.minima[0].cost < p.minima[1].cost ? 0 : 1;
    EXPECT_EQ(spread.least, least);
    if (gap <= tolerance) {
      ++within;
      EXPECT_EQ(spread.within, 2) << weight;
      EXPECT_GT(spread.variance(0), 1.0) << weight;  // (2 |theta|)^2 / 2, about 2
    } else {
      ++outside;
      EXPECT_EQ(spread.within, 1) << weight;
      EXPECT_EQ(spread.variance(0), 0.0) << weight;
      EXPECT_NEAR(spread.nearest_outside, gap / tolerance, 1e-9 * gap / tolerance);
      EXPECT_LT(p.minima[least].theta(0), 0.0);  // the least is the truth's
    }
  }
  // both verdicts met over the weights (else the problem does not test the tolerance)
  EXPECT_GE(within, 1);
  EXPECT_GE(outside, 1);
}

// The held-constants (consider) part on a clustered fit with a constant held: y = theta0
// + theta1 x + offset_s z + k exp(c x) + noise, theta free, each cluster's offset its start
// parameter, c held at c0 where the data were made with another c. The fit is linear in
// theta and the offsets, so a refit at any c is one solve. With k small the log hardly
// sees c (the range's spread counts); with k large it pins c (the part shrinks).
struct HeldProblem {
  std::vector<Eigen::VectorXd> x, z, y;  // per cluster
  double k = 1.0;
};

HeldProblem MakeHeldProblem(int clusters, int rows, double c_true, double k, double noise,
                            std::mt19937_64& rng) {
  std::normal_distribution<double> n(0.0, 1.0);
  HeldProblem p;
  p.k = k;
  for (int s = 0; s < clusters; ++s) {
    Eigen::VectorXd x(rows), z(rows), y(rows);
    const double offset = n(rng), shift = 0.3 * n(rng);
    for (int i = 0; i < rows; ++i) {
      x(i) = shift - 1.0 + 2.0 * i / (rows - 1.0);
      z(i) = std::exp(-i / 3.0);
      y(i) = 1.0 + 2.0 * x(i) + offset * z(i) + k * std::exp(c_true * x(i)) + noise * n(rng);
    }
    p.x.push_back(x);
    p.z.push_back(z);
    p.y.push_back(y);
  }
  return p;
}

// the joint least-squares theta with c held at `c`
Eigen::Vector2d HeldRefit(const HeldProblem& p, double c) {
  const int g = static_cast<int>(p.x.size());
  int m = 0;
  for (const Eigen::VectorXd& x : p.x) m += static_cast<int>(x.size());
  Eigen::MatrixXd a = Eigen::MatrixXd::Zero(m, 2 + g);
  Eigen::VectorXd b(m);
  for (int s = 0, row = 0; s < g; ++s) {
    for (Eigen::Index i = 0; i < p.x[s].size(); ++i, ++row) {
      a(row, 0) = 1.0;
      a(row, 1) = p.x[s](i);
      a(row, 2 + s) = p.z[s](i);
      b(row) = p.y[s](i) - p.k * std::exp(c * p.x[s](i));
    }
  }
  return a.colPivHouseholderQr().solve(b).head<2>();
}

// at the fit with c held at c0: each cluster's score (its offset eliminated) and its view
// of a step dc of c (r = model - y at the optimum, d = r(c0 + dc) - r(c0))
struct HeldScores {
  std::vector<ClusterScore> whole;
  std::vector<HeldStepScore> step;
};

HeldScores HeldScoresAt(const HeldProblem& p, double c0, double dc) {
  const Eigen::Vector2d theta = HeldRefit(p, c0);
  std::vector<double> offsets;
  HeldScores out;
  for (std::size_t s = 0; s < p.x.size(); ++s) {
    const Eigen::Index rows = p.x[s].size();
    Eigen::MatrixXd jp(rows, 2), jb(rows, 1);
    Eigen::VectorXd r(rows), d(rows);
    for (Eigen::Index i = 0; i < rows; ++i) {
      const double x = p.x[s](i);
      jp(i, 0) = 1.0;
      jp(i, 1) = x;
      jb(i, 0) = p.z[s](i);
      r(i) = theta(0) + theta(1) * x + p.k * std::exp(c0 * x) - p.y[s](i);
      d(i) = p.k * (std::exp((c0 + dc) * x) - std::exp(c0 * x));
    }
    // the offsets' own normal equations are solved by the elimination: r may keep them
    out.whole.push_back(EliminatedScore(jp, jb, r));
    out.step.push_back(HeldStepScoreOf(jp, jb, r, d));
  }
  return out;
}

TEST(FitUncertainty, TheHeldPartsShiftIsARefitsAtTheSteppedConstant) {
  std::mt19937_64 rng(11);
  const double c0 = 0.5, dc = 0.05;
  const HeldProblem p = MakeHeldProblem(12, 30, c0, 1.0, 0.05, rng);
  const HeldScores at = HeldScoresAt(p, c0, dc);
  const std::vector<HeldConstantPart> parts =
      EstimateHeldParts(at.whole, {at.step}, {{-3.0, 3.0}}, 0.05 * 0.05);
  ASSERT_EQ(parts.size(), 1u);
  // the fit is linear in theta: one Gauss-Newton step is the refit's shift exactly
  const Eigen::Vector2d refit = HeldRefit(p, c0 + dc) - HeldRefit(p, c0);
  for (int i = 0; i < 2; ++i) {
    EXPECT_NEAR(parts[0].shift(i), refit(i), 1e-9 * std::max(1.0, std::abs(refit(i)))) << i;
  }
  EXPECT_GT(std::abs(refit(1)), 1e-3);  // the constant moves theta1 (else nothing is tested)
  // the log's own estimate of c (made at c0): within its noise of c0
  EXPECT_LT(std::abs(parts[0].data_step), 4.0 * std::sqrt(parts[0].data_variance));
  // a combination's variance: each constant's (mean^2 + variance) (w' shift)^2, summed
  const Eigen::Vector2d w(0.0, 1.0);
  const double one = (parts[0].mean * parts[0].mean + parts[0].variance) *
                     parts[0].shift(1) * parts[0].shift(1);
  EXPECT_NEAR(HeldVarianceOf({parts[0], parts[0]}, w), 2.0 * one, 1e-15);
  EXPECT_NEAR(HeldStdErrorOf(parts[0], w), std::sqrt(one), 1e-15);
  // no step, no part: a log that does not see it, its prior alone times a zero shift
  const std::vector<HeldConstantPart> none =
      EstimateHeldParts(at.whole, {HeldScoresAt(p, c0, 0.0).step}, {{0.0, 0.0}}, 0.05 * 0.05);
  EXPECT_EQ(none[0].shift.norm(), 0.0);
  EXPECT_EQ(HeldVarianceOf(none, w), 0.0);
}

// the share of intervals theta1 +- 1.96 sqrt(white + held) (and without the held part)
// that hold the truth over fits of data made with c drawn from the held value's spread,
// and the errors' root mean square against the parts' predicted one
struct HeldCoverage {
  double with = 0.0, without = 0.0;
  double rms_error = 0.0, rms_predicted = 0.0;
};

HeldCoverage HeldCoverageOf(double k, double sigma_c, int trials, std::uint64_t seed) {
  const double c0 = 0.5, noise = 0.05;
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> n(0.0, 1.0);
  HeldCoverage out;
  for (int t = 0; t < trials; ++t) {
    const double c = c0 + sigma_c * n(rng);
    const HeldProblem p = MakeHeldProblem(8, 25, c, k, noise, rng);
    const HeldScores at = HeldScoresAt(p, c0, sigma_c);
    const FitUncertainty u = EstimateFitUncertainty(at.whole, {});
    const double white = noise * noise * u.white(1, 1);
    // the range: 4 standard deviations either way (the prior is normal here)
    const double held = HeldVarianceOf(
        EstimateHeldParts(at.whole, {at.step}, {{-4.0, 4.0}}, noise * noise),
        Eigen::Vector2d(0.0, 1.0));
    const double error = HeldRefit(p, c0)(1) - 2.0;
    out.with += (std::abs(error) <= 1.96 * std::sqrt(white + held)) / double(trials);
    out.without += (std::abs(error) <= 1.96 * std::sqrt(white)) / double(trials);
    out.rms_error += error * error / trials;
    out.rms_predicted += (white + held) / trials;
  }
  out.rms_error = std::sqrt(out.rms_error);
  out.rms_predicted = std::sqrt(out.rms_predicted);
  return out;
}

TEST(FitUncertainty, TheHeldPartHoldsTheSpreadOfAConstantTheLogCannotPin) {
  // the constant's term small against the noise: the log hardly sees c, the held part
  // keeps most of its spread; the noise's interval alone misses
  const HeldCoverage faint = HeldCoverageOf(0.05, 0.2, 300, 12);
  EXPECT_GE(faint.with, 0.92);
  EXPECT_LE(faint.with, 0.985);
  EXPECT_LT(faint.without, 0.75);
  EXPECT_NEAR(faint.rms_error, faint.rms_predicted, 0.12 * faint.rms_error);
}

TEST(FitUncertainty, ALogThatPinsTheConstantShrinksTheHeldPart) {
  // the constant's term large: the log pins c, so the error the held constant makes is
  // the log's own estimate of it; the intervals hold without widening to the range
  const HeldCoverage clear = HeldCoverageOf(1.0, 0.2, 300, 13);
  EXPECT_GE(clear.with, 0.92);
  EXPECT_LE(clear.with, 0.985);
  EXPECT_LT(clear.without, 0.5);
  EXPECT_NEAR(clear.rms_error, clear.rms_predicted, 0.12 * clear.rms_error);
}


// an estimate's interval parts by hand: three parameters, the second held on a bound
// (outside the free parameters' uncertainty), one split, two minima within the noise and
// one held constant, for the combination w = (2, 7, -1), its free part (2, -1)
TEST(FitUncertainty, AnIntervalsPartsAreThoseOfItsCombinationByHand) {
  FitUncertainty u;
  u.sandwich = (Eigen::MatrixXd(2, 2) << 4.0, 1.0, 1.0, 9.0).finished();
  u.jackknife = (Eigen::MatrixXd(2, 2) << 1.0, 0.0, 0.0, 16.0).finished();
  u.white = Eigen::MatrixXd::Identity(2, 2);
  u.mismatch_variance = Eigen::Vector2d(1.0, 4.0);
  SplitMismatch split;
  split.name = "halves";
  split.contrast = Eigen::Vector2d(0.5, -1.0);
  split.contrast_noise = Eigen::Vector2d(0.1, 0.2);
  split.variance = Eigen::Vector2d(0.25, 1.0);
  u.splits = {split};
  const std::vector<int> free = {0, 2};
  MinimaSpread minima;
  minima.deviations = {Eigen::Vector3d::Zero(), Eigen::Vector3d(1.0, 1.0, 1.0)};
  HeldConstantPart held;
  held.shift = Eigen::Vector3d(0.0, 1.0, 0.5);
  held.mean = 1.0;
  held.variance = 3.0;
  const Eigen::Vector3d w(2.0, 7.0, -1.0);
  const std::vector<std::string> keys = {"friction.bristle_stiffness_n_per_m"};
  const IntervalParts p = IntervalPartsOf(w, u, free, minima, {held}, keys);
  EXPECT_DOUBLE_EQ(p.sandwich, std::sqrt(21.0));  // 4 * 4 - 2 * 2 * 1 + 9 * 1
  EXPECT_DOUBLE_EQ(p.jackknife, std::sqrt(20.0));  // 1 * 4 + 16 * 1
  EXPECT_DOUBLE_EQ(p.robust, std::sqrt(21.0));
  EXPECT_DOUBLE_EQ(p.mismatch, 4.0);  // 2 * 1 + 1 * 2
  ASSERT_EQ(p.splits.size(), 1u);
  EXPECT_EQ(p.splits[0].name, "halves");
  EXPECT_DOUBLE_EQ(p.splits[0].mismatch, 2.0);        // 2 * 0.5 + 1 * 1
  EXPECT_DOUBLE_EQ(p.splits[0].contrast, 2.0);        // 2 * 0.5 + (-1) (-1)
  EXPECT_DOUBLE_EQ(p.splits[0].contrast_noise, 0.4);  // 2 * 0.1 + 1 * 0.2
  EXPECT_DOUBLE_EQ(p.minima, std::sqrt(32.0));  // w' d = 8 and 0: (64 + 0) / 2
  ASSERT_EQ(p.held_by_constant.size(), 1u);
  EXPECT_EQ(p.held_by_constant[0].key, keys[0]);
  EXPECT_DOUBLE_EQ(p.held_by_constant[0].std_error, 13.0);  // sqrt(1 + 3) |7 - 0.5|
  EXPECT_DOUBLE_EQ(p.held, 13.0);
  EXPECT_DOUBLE_EQ(p.total, std::sqrt(21.0 + 16.0 + 32.0 + 169.0));
  EXPECT_FALSE(p.mismatch_dominates);

  // the other sums: the same figures to rounding
  const IntervalParts h = IntervalPartsOf(w, u, free, minima, {held}, keys, {false, true});
  ASSERT_EQ(h.splits.size(), 1u);
  EXPECT_NEAR(h.splits[0].contrast, 2.0, 1e-15);
  EXPECT_NEAR(h.splits[0].contrast_noise, 0.4, 1e-15);
  EXPECT_NEAR(h.total, p.total, 1e-14 * p.total);

  // a mismatch above the robust part dominates: 2 * 3 + 1 * 2 = 8 > sqrt(21)
  u.mismatch_variance = Eigen::Vector2d(9.0, 4.0);
  const IntervalParts m = IntervalPartsOf(w, u, free, minima, {held}, keys);
  EXPECT_DOUBLE_EQ(m.mismatch, 8.0);
  EXPECT_TRUE(m.mismatch_dominates);

  // no cluster (the uncertainty's matrices empty): its parts zero, the minima's and the
  // held constant's remain; no minima and no held constants: nothing at all
  const IntervalParts none = IntervalPartsOf(w, FitUncertainty{}, free, minima, {held}, keys);
  EXPECT_EQ(none.sandwich, 0.0);
  EXPECT_EQ(none.mismatch, 0.0);
  EXPECT_TRUE(none.splits.empty());
  EXPECT_DOUBLE_EQ(none.total, std::sqrt(32.0 + 169.0));
  const IntervalParts bare = IntervalPartsOf(w, FitUncertainty{}, free, MinimaSpread{}, {}, {});
  EXPECT_EQ(bare.total, 0.0);
  EXPECT_THROW(IntervalPartsOf(w, u, free, minima, {held}, {}), std::invalid_argument);
}

}  // namespace
}  // namespace pneumarm::identify
