#pragma once
// Runs the cases of a sweep on threads: each case's experiment built from the sweep
// (sweep_spec.hpp), run headless (experiment/runner.hpp) on a compiled model shared by
// every case that compiles to the same one, and measured (experiment/metrics.hpp). A
// case that fails (a value the loader refuses, a diverging simulation) gives its
// error instead of metrics; the sweep goes on.

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

#include "pneumarm/experiment/metrics.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"

namespace pneumarm::sweep {

// the K-th (1-based) of N disjoint slices of the cases: case i is in slice i % N + 1
struct Shard {
  std::size_t index = 1;  // K in [1, N]
  std::size_t count = 1;  // N >= 1
};

// parses "K/N" (1 <= K <= N); throws InputError naming `flag`
Shard ParseShard(const std::string& text, const std::string& flag);

// the case indices of `shard` among `total` cases, ascending
std::vector<std::size_t> ShardCases(std::size_t total, const Shard& shard);

// the order in which a job array's task that claims its cases walks all `total`: its
// own slice (ShardCases) ascending, then the other cases from the last down, so that
// it takes over the ends of the slices other tasks have not reached yet
std::vector<std::size_t> ClaimOrder(std::size_t total, const Shard& shard);

// the metrics of a case, the columns of its row in results.csv, in order
const std::vector<std::string>& MetricColumns();

// the values of `metrics` in the order of MetricColumns()
std::vector<double> MetricValues(const experiment::RunMetrics& metrics);

// how a case failed, from the type of its error
enum class CaseFailure {
  kNone,       // it ran and was measured
  kInput,      // a value the reader or the checks refuse (InputError)
  kDiverged,   // the simulation diverged (sim::UnstableSimulation)
  kNonFinite,  // it ran, but a metric came out infinite (never averaged)
  kInternal,   // any other exception: a defect
};

// "none", "input", "diverged", "non_finite", "internal"
const char* CaseFailureName(CaseFailure failure);

// the failure named `name` (CaseFailureName); false when no failure has that name
bool CaseFailureNamed(const std::string& name, CaseFailure* failure);

// what one case gave
struct CaseResult {
  std::size_t index = 0;           // in SweepSpec::cases
  bool ok = false;                 // ran and was measured (failure == kNone)
  CaseFailure failure = CaseFailure::kNone;
  experiment::RunMetrics metrics;  // when ok
  std::string error;               // when not ok: one line naming what failed
  // CaseSpecHash of its spec; a case whose spec could not be built: the hash of the
  // sweep's hash and the case's values
  std::string spec_hash;
};

// called after each case with the counts so far (serialised; from the workers)
using Progress = std::function<void(std::size_t done, std::size_t total, std::size_t failed)>;

// asked before a case is started (from the workers, concurrently): true when this run
// takes the case, false when another took it
using Claim = std::function<bool(std::size_t index)>;

// runs the cases `indices` of `sweep` on `jobs` threads (0: one per core, config/
// worker_threads.hpp); results in the order of
// `indices`, the same whatever `jobs` is. With `claim`, only the cases it grants are run
// and returned (in the order of `indices`)
std::vector<CaseResult> RunCases(const SweepSpec& sweep, const std::vector<std::size_t>& indices,
                                 int jobs, const Progress& progress = {}, const Claim& claim = {});

}  // namespace pneumarm::sweep
