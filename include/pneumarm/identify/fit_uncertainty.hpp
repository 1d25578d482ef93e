#pragma once
// The intervals of a multiple-shooting least-squares fit whose data fall into clusters
// (the piston fit's segments, each with its own start parameters), at the optimum and
// from the clusters' Jacobians alone (no refit):
// - the cluster-robust sandwich, G/(G-1) H^-1 (sum_s g_s g_s') H^-1, which holds the
//   clusters' scatter (residuals correlated within a cluster, a misfit that varies
//   from cluster to cluster);
// - the delete-one-cluster jackknife, each deletion one Gauss-Newton step from the
//   optimum, theta_(-s) - theta = (H - H_s)^-1 g_s: the sandwich with each cluster's
//   score undone of its own leverage (the scores at the optimum are shrunk by the
//   cluster's share of the information, which the sandwich's G/(G-1) does not undo
//   when few clusters carry a parameter);
// - a model-mismatch term, a specification test in Hausman's spirit: the data split in
//   two parts (by channel, by time, by speed), the one-step estimates each part alone
//   gives from the optimum, theta_k = theta - H_k^-1 g_k. A model that describes the
//   data makes them agree within their noise (the contrast's own cluster scatter); what
//   they disagree by beyond it is a model error the two parts see differently: the
//   mismatch variance is the parts' estimates' spread about the full estimate (their
//   information-weighted mean), each weighted by its share of the information.
// What no split can see is a bias every part shares equally: the mismatch term is a
// lower bound of the model error, not its measure.
// - a multiple-minima term: of the minima the fit ended in from several starts, those
//   whose costs lie within the noise of the least's, their spread about it (a choice
//   among minima the data cannot tell apart).
//
// Every matrix is over the q free parameters, in the fit's (scaled) units.

#include <string>
#include <utility>
#include <vector>

#include <Eigen/Dense>

namespace pneumarm::identify {

// one cluster's Gauss-Newton information J'J and score J'r over the free parameters,
// its own start parameters eliminated (Schur complement)
struct ClusterScore {
  Eigen::MatrixXd information;
  Eigen::VectorXd score;
};

// from a cluster's residuals r, their Jacobian jp over the free parameters and jb over
// the cluster's own start parameters (any rows: all of the cluster's, or one channel's);
// start parameters the rows do not see (a null direction of jb' jb) are left out
ClusterScore EliminatedScore(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                             const Eigen::VectorXd& r);

// a cluster's contribution to each part of a split of its residuals: the residuals
// with `in_first` true, and the others (each part's start parameters eliminated apart)
std::pair<ClusterScore, ClusterScore> SplitResiduals(const Eigen::MatrixXd& jp,
                                                     const Eigen::MatrixXd& jb,
                                                     const Eigen::VectorXd& r,
                                                     const std::vector<bool>& in_first);

// the data split in two parts: per cluster each part's contribution (a zero one where
// the cluster lies in the other part) and the group within which the contrast's
// per-cluster terms are centred (a split of clusters: the part; a split of each
// cluster's rows: one group)
struct DataSplit {
  std::string name;
  std::vector<ClusterScore> first;   // one per cluster
  std::vector<ClusterScore> second;  // one per cluster
  std::vector<int> group;            // one per cluster
};

// a split's verdict, per free parameter
struct SplitMismatch {
  std::string name;
  Eigen::VectorXd contrast;        // theta_first - theta_second, one step each [scaled]
  Eigen::VectorXd contrast_noise;  // its standard deviation from the clusters' scatter
  Eigen::VectorXd variance;        // the mismatch variance of the full estimate
};

struct FitUncertainty {
  Eigen::MatrixXd sandwich;   // cluster-robust, G/(G-1) H^-1 M H^-1
  Eigen::MatrixXd jackknife;  // delete-one-cluster, one Gauss-Newton step each
  Eigen::MatrixXd white;      // H^-1 (times the residuals' variance by the caller)
  std::vector<SplitMismatch> splits;
  Eigen::VectorXd mismatch_variance;  // per parameter, the largest over the splits
};

// the part of a split's disagreement beyond its noise counts where it exceeds this many
// standard deviations of the noise: the contrast's square less this multiple squared of
// its noise variance (1.96: what the noise alone exceeds in 5 % of the fits; a smaller
// one makes a model of the class widen its intervals by chance, docs/identify.md)
inline constexpr double kMismatchNoiseMultiple = 1.96;

// the sandwich, the jackknife and each split's mismatch variance over the clusters
// `whole` (at least 2); an empty split list gives a zero mismatch
FitUncertainty EstimateFitUncertainty(const std::vector<ClusterScore>& whole,
                                      const std::vector<DataSplit>& splits);

// a minimum a fit ended in from one of its starts (the first fit, each restart, each
// probe about the kept minimum): its cost and parameters [the fit's (scaled) units]
struct FitMinimum {
  double cost = 0.0;  // 0.5 sum of squared residuals [-]
  Eigen::VectorXd theta;
};

// two minima are within the noise of each other when their costs differ by less than
// the noise makes of the difference. Two fits of the same rows whose predictions differ
// by d (per residual) differ in cost by Delta = 0.5 |d|^2 - d'e, e the sensors' noise of
// variance sigma^2 per residual: Delta's noise is sigma |d| = sigma sqrt(2 Delta) (the
// model part), so a Delta below kMinimaNoiseMultiple sigma sqrt(2 Delta), that is
// Delta < 2 kMinimaNoiseMultiple^2 sigma^2, is one the noise alone gives (in its 5 %
// tail at 1.96); 2 Delta / sigma^2 < 15.4 is the likelihood ratio test of the two at
// about 5 % with 7 parameters (chi^2(7) 95 %: 14.1). White noise assumed: residuals
// correlated along a segment make the true tolerance larger
inline constexpr double kMinimaNoiseMultiple = 1.96;

// the cost difference within the noise [the cost's units], from the noise's variance
// per residual in the cost's units (the noise floor's cost 2 C_0 / N over its N residuals)
double MinimaCostTolerance(double noise_variance_per_residual);

// the multiple-minima part: of the minima whose cost lies within `tolerance` of the
// least's (the least among them, at zero distance), the mean squared distance of their
// parameters from the least's, per parameter. It is the variance about the kept estimate
// of a choice among minima the data cannot tell apart, each as likely: where two are
// within the noise, the kept one's interval reaches the other (its half-width t
// |d| / sqrt(2) > |d| for t > 1.41)
struct MinimaSpread {
  Eigen::VectorXd variance;  // per parameter [scaled units squared]
  // the minima within the tolerance, each one's parameters less the least's (the least's
  // own, zero, among them): a combination w's variance is the mean of (w' d)^2
  std::vector<Eigen::VectorXd> deviations;
  int within = 0;            // the minima within the tolerance, the least included
  int least = -1;            // the index of the least cost (-1: no minimum)
  // the least cost gap above the least's of a minimum outside the tolerance, over the
  // tolerance (infinity where there is none) [-]
  double nearest_outside = 0.0;
};
MinimaSpread EstimateMinimaSpread(const std::vector<FitMinimum>& minima, double tolerance);
// the multiple-minima variance of the combination w' theta (scaled units): the mean of
// (w' d)^2 over the minima within the tolerance
double MinimaVarianceOf(const MinimaSpread& spread, const Eigen::VectorXd& w);

// the held-constants (consider) part, Schmidt's consider covariance: the fit holds a
// model constant c at an assumed value c0, and a step of it by dc (one standard
// deviation of its stated range) changes the residuals at the optimum by d = r(c0 + dc)
// - r(c0) (a forward difference over the step). To first order the fit's estimate then
// moves by S = -H^-1 sum_s g_s(d) per step, g_s(d) the cluster's score of d with its own
// start parameters eliminated and H the whole information. The estimate's error from
// the constant is S (c - c0) / dc; its mean square over what is known of c is the
// part's variance. What is known of c: its stated range (a prior of mean c0 and
// variance dc^2) and the log itself, which sees c through d: the data's one-step
// estimate of (c - c0) / dc is -s / I with variance sigma^2 / I, I = d'd less what the
// free parameters and the start parameters absorb of it (the Schur complement), s = d'r
// the same way, sigma^2 the residuals' variance. Their combination (the posterior of a
// normal prior and the data) has mean m and variance v, m clipped into the stated range;
// the part's variance of a combination w is then sum over the constants of (m^2 + v)
// (w' S)^2 (the constants independent). A log that pins the constant at c0 (a model of
// its class) leaves the part small; one that sees no difference keeps the range's spread;
// one that wants c elsewhere (up to the range's end) widens the interval by as much as the
// estimate would move. A bias every part of the data shares: what the mismatch part
// cannot see

// one cluster's view of one constant's step: d's scores, the start parameters eliminated
struct HeldStepScore {
  Eigen::VectorXd cross;     // of the free parameters, J_p' d [q]
  double information = 0.0;  // d'd
  double score = 0.0;        // d'r
};
// from the cluster's Jacobians jp (free parameters) and jb (its start parameters), its
// residuals r and their change d over the constant's step
HeldStepScore HeldStepScoreOf(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                              const Eigen::VectorXd& r, const Eigen::VectorXd& d);

struct HeldConstantPart {
  Eigen::VectorXd shift;  // the estimate's shift per step, S [scaled units]
  // the data's one-step estimate of (c - c0) / dc and its variance (infinity where the
  // log does not see the constant) [steps, steps^2]
  double data_step = 0.0;
  double data_variance = 0.0;
  // the combination's mean (clipped into the range) and variance [steps, steps^2]
  double mean = 0.0;
  double variance = 1.0;
};
// per constant: its clusters' step scores (one per cluster of `whole`), and the stated
// range in steps about c0, (lower - c0) / dc .. (upper - c0) / dc (either order);
// `residual_variance` the residuals' variance sigma^2 [the residuals' units squared]
std::vector<HeldConstantPart> EstimateHeldParts(
    const std::vector<ClusterScore>& whole,
    const std::vector<std::vector<HeldStepScore>>& step_scores,
    const std::vector<std::pair<double, double>>& range_in_steps, double residual_variance);
// the held-constants variance of the combination w' theta: the sum over the constants of
// (mean^2 + variance) (w' shift)^2
double HeldVarianceOf(const std::vector<HeldConstantPart>& parts, const Eigen::VectorXd& w);
// one constant's standard deviation of w' theta: sqrt(mean^2 + variance) |w' shift|
double HeldStdErrorOf(const HeldConstantPart& part, const Eigen::VectorXd& w);

// one estimate's 95 % interval and its parts, standard errors in the estimate's unit
// (IntervalPartsOf; the piston fit's and the friction fit's intervals): the interval is
// value +- t_quantile * total
struct IntervalParts {
  double sandwich = 0.0;   // cluster-robust over the segments (PistonFit::std_error)
  double jackknife = 0.0;  // delete-one-segment, one Gauss-Newton step each
  double robust = 0.0;     // the robust part the interval uses: the larger of the two
  // the model-mismatch part: the largest over the splits of the data
  // (EstimateFitUncertainty; PistonFit's splits: position against pressures, slow against
  // fast rows, small against large commands, extending against retracting, first against
  // second half) of what their one-step estimates disagree by beyond their noise
  double mismatch = 0.0;
  // each split's: the one-step estimates of its two parts, their difference, that
  // difference's noise (its segments' scatter) and the mismatch part it gives
  struct Split {
    std::string name;
    double contrast = 0.0;        // the first part's estimate minus the second's
    double contrast_noise = 0.0;  // its standard deviation from the segments' scatter
    double mismatch = 0.0;
  };
  std::vector<Split> splits;
  // the multiple-minima part: the spread about the kept estimate of the minima the first
  // fit and its restarts ended in whose costs lie within the noise of the least's
  // (EstimateMinimaSpread; zero where one minimum is within it)
  double minima = 0.0;
  // the held-constants (consider) part: the estimate's standard deviation from the model
  // constants the fit holds at the profile's values (identify/held_constants, each with
  // its stated spread; EstimateHeldParts), the constants in quadrature, and each one's
  // contribution (its key under pneumatics.)
  double held = 0.0;
  struct Held {
    std::string key;
    double std_error = 0.0;
  };
  std::vector<Held> held_by_constant;
  double total = 0.0;  // robust, mismatch, minima and held in quadrature
  bool mismatch_dominates = false;  // mismatch > robust
};

// how IntervalPartsOf sums. The piston fit's intervals and the friction fit's were
// written apart and sum the same quantities in different orders; each keeps its own, so
// that its intervals stay the same to the bit (the two differ in the last bits only)
struct IntervalSums {
  // a split's contrast w' c and its noise |w|' n: term by term in the free parameters'
  // order (true: the piston fit's), or as Eigen's dot products of w's free part (false:
  // the friction fit's; their vectorised partial sums add in another order)
  bool contrast_term_by_term = true;
  // the total: the square root of the four parts' squares summed (false: the piston
  // fit's), or std::hypot(std::hypot(robust, mismatch), std::hypot(minima, held)) (true:
  // the friction fit's std::hypot(robust, mismatch), it has no minima or held parts and
  // hypot(x, 0) is |x|)
  bool total_by_hypot = false;
};

// one estimate's interval parts, the estimate a combination w' theta of a fit's n
// parameters theta (scaled units; w times a parameter's scale along its axis gives that
// parameter's own interval): `u` over the q free ones, its i-th the fit's parameter
// free[i] (the others held on a bound, outside u), the minima's spread and each held
// constant's shift over all n (an empty spread and no held constants: no such parts),
// one key in held_keys per held constant. The sandwich's and the jackknife's
// parts are sqrt(w' C w) (C put back among the n, the held parameters' rows and columns
// zero), the robust the larger; the mismatch parts are per parameter, a combination's
// taken as that of perfectly correlated errors (the larger: |w_i| sqrt(variance_i)
// summed); a split's contrast and its noise w' c and |w|' n over the free parameters; the
// minima's part the root of MinimaVarianceOf, the held of HeldVarianceOf. Where u is not
// over q parameters (no cluster: its matrices empty) its parts are zero
IntervalParts IntervalPartsOf(const Eigen::VectorXd& w, const FitUncertainty& u,
                              const std::vector<int>& free, const MinimaSpread& minima,
                              const std::vector<HeldConstantPart>& held,
                              const std::vector<std::string>& held_keys,
                              const IntervalSums& sums = {});

// whether a fit has reached its minimum: the Gauss-Newton step from where it ended,
// delta = -H^-1 g over the clusters' summed information and score, measured in white
// standard errors, sqrt(delta' H delta / sigma^2) = sqrt(g' H^-1 g / sigma^2) with
// sigma^2 the noise's variance per residual in the cost's units. It bounds what the
// step would move any combination w' theta by, in units of that combination's own
// white standard error; the cost it would lower is 0.5 sigma^2 times its square. A
// least-squares solver that stops on its relative cost decrease or its iteration limit
// in a flat valley (a small eigenvalue of H, the friction's F_c, F_s - F_c and C_f
// moving together) can end many standard errors short of the minimum along it
// (docs/identify.md, "Coverage of the intervals")
double GaussNewtonStepLength(const std::vector<ClusterScore>& clusters,
                             double noise_variance_per_residual);
// a cluster's own start parameters' part of that step (the elimination's back
// substitution): for a step delta of the free parameters, -(jb' jb)^+ jb' (r + jp delta)
struct ClusterStartStep {
  Eigen::MatrixXd coupling;  // (jb' jb)^+ jb' jp
  Eigen::VectorXd offset;    // (jb' jb)^+ jb' r
  Eigen::VectorXd Step(const Eigen::VectorXd& delta) const { return -(offset + coupling * delta); }
};
ClusterStartStep StartStepOf(const Eigen::MatrixXd& jp, const Eigen::MatrixXd& jb,
                             const Eigen::VectorXd& r);
// a fit counts as converged when that step is at most this many standard errors: it
// would move no estimate by more than a quarter of its standard error, and a 95 %
// interval's coverage by less than 1 % (fixed before the coverage study counted)
inline constexpr double kConvergedStepLength = 0.25;

// the clusters split by a per-cluster flag (true: the first part), grouped by part
DataSplit SplitOfClusters(const std::string& name, const std::vector<ClusterScore>& whole,
                          const std::vector<bool>& in_first);

}  // namespace pneumarm::identify
