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

// what one case gave
struct CaseResult {
  std::size_t index = 0;           // in SweepSpec::cases
  bool ok = false;                 // ran and was measured
  experiment::RunMetrics metrics;  // when ok
  std::string error;               // when not ok: one line naming what failed
};

// called after each case with the counts so far (serialised; from the workers)
using Progress = std::function<void(std::size_t done, std::size_t total, std::size_t failed)>;

// asked before a case is started (from the workers, concurrently): true when this run
// takes the case, false when another took it
using Claim = std::function<bool(std::size_t index)>;

// runs the cases `indices` of `sweep` on `jobs` threads (>= 1); results in the order of
// `indices`, the same whatever `jobs` is. With `claim`, only the cases it grants are run
// and returned (in the order of `indices`)
std::vector<CaseResult> RunCases(const SweepSpec& sweep, const std::vector<std::size_t>& indices,
                                 int jobs, const Progress& progress = {}, const Claim& claim = {});

}  // namespace pneumarm::sweep
