#pragma once
// `pneumarm compare`'s sequence, for the command line and Python alike: every controller
// of a comparison file on the same sampled rigs (one sweep per controller, written to
// DIR/sweeps and run by the sweep path: locally, one slice, or as Slurm job arrays),
// then DIR/runs/<law>/ (each sweep's results table), comparison.json, distributions.csv,
// pairwise.csv, comparison.md, box_<metric>.png and error_traces.png; or the slices of
// earlier runs gathered and analysed.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <string>
#include <utility>
#include <vector>

#include "pneumarm/config/atomic_file.hpp"
#include "pneumarm/spec/field_paths.hpp"

namespace pneumarm::sweep {

// what `pneumarm compare` is asked
struct CompareRequest {
  std::filesystem::path file;  // the comparison file (config/comparisons/*.yaml)
  // the output folder: staged and replaced when complete; with `slurm` filled in place
  // by the jobs
  std::filesystem::path out;
  int jobs = 0;  // parallel cases (0: one per core); with `slurm` each task's (0: 1)
  std::string shard;  // "K/N": only slice K of N of every controller's rigs (runs/ only)
  std::vector<std::filesystem::path> shards;  // gather these slices and analyse them
  bool slurm = false;         // one Slurm job array per controller, submitted and waited for
  std::size_t array = 0;      // with `slurm`: array tasks per controller (0: the rigs, <= 64)
  double wait_timeout_s = 86400.0;  // with `slurm`: give up after this per job [s]
  // with `slurm`: the pneumarm program the tasks run (empty: this process's executable)
  std::filesystem::path program;
  // a line of progress (each controller's rigs run, each job submitted); none: silent
  std::function<void(const std::string& line)> progress;
  // the comparison file's own keys set over it (`compare --set cases=20`), read as the
  // same keys in the file would be (LoadComparison)
  spec::KeyValues set;
  // files written into the output folder beside the outputs: the caller's record of how
  // the folder was made (the command line's set.yaml)
  config::FolderRecords records;
};

struct CompareResult {
  std::string markdown;  // comparison.md's tables (empty for a slice)
  std::string summary;   // one line: what was run or gathered, and where it went
};

// the request checked (one mode of shard, shards and slurm; array only with slurm), the
// comparison loaded (LoadComparison) and every input and output refused before any
// rig runs; then the sequence of its mode. Throws InputError naming the option or the
// file; a stop signal (config/interruption.hpp) throws config::Interrupted and leaves
// no folder (a Slurm run's folder is filled in place)
CompareResult Compare(const CompareRequest& request);

}  // namespace pneumarm::sweep
