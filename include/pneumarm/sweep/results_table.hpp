#pragma once
// The output of a sweep or of one shard of it, a folder with two files:
//  - results.csv: a header (index, the parameter paths, the metrics, error) and one row
//    per case in index order: its values as written into the YAML, its metrics (%.9g,
//    empty when undefined or failed) and its error (quoted, empty when it ran)
//  - summary.json: the sweep's name, spec hash and design, the shard, the counts of
//    cases, failed cases and, per metric, count/min/mean/max over the cases that ran,
//    computed from the metrics as results.csv holds them (so a gathered table
//    summarises the same), and per row ("rows") its case index, the hash of its case's
//    spec (CaseSpecHash), how it failed ("none", "input", "diverged", "non_finite",
//    "internal") and the hash of the row (its spec hash, failure and CSV record): a
//    row edited after the run, or moved to another case, no longer matches its hash
// Nothing in either depends on the machine, the threads or the time of the run.
// Reading a table back refuses, naming line, case and column, a metric cell that is not
// a finite number (an undefined metric is an empty cell), a cell of a numeric key's
// column that is not a finite number, and a row that does not match its hash.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumarm/sweep/sweep_runner.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"

namespace pneumarm::sweep {

// one row of a results table: one case
struct ResultRow {
  std::size_t index = 0;            // in SweepSpec::cases
  std::vector<std::string> values;  // per parameter: as written into the YAML
  // per MetricColumns(): as results.csv holds it (%.9g); NaN when undefined or failed
  std::vector<double> metrics;
  CaseFailure failure = CaseFailure::kNone;
  std::string error;                // when failed: one line naming what failed
  std::string spec_hash;            // CaseSpecHash of the case (CaseResult::spec_hash)
  bool ran() const { return failure == CaseFailure::kNone; }
};

// the record of `row` in results.csv (without its line break)
std::string RowText(const ResultRow& row);

// the hash of `row`: over its spec hash, its failure and RowText (16 hex digits)
std::string RowHash(const ResultRow& row);

struct ResultsTable {
  std::string sweep;        // SweepSpec::name
  std::string hash;         // SweepSpec::hash
  std::string design;       // DesignName()
  std::size_t total_cases = 0;  // of the whole sweep
  Shard shard;                  // {1, 1}: the whole sweep
  // a job array task's shard: the cases it claimed (any of the sweep's), not the slice
  // i % N; summary.json's shard says "cases": "claimed"
  bool claimed = false;
  std::vector<std::string> header;  // results.csv's columns
  std::vector<ResultRow> rows;      // in index order
};

// the table of `results` (cases of `shard` of `sweep`, in index order)
ResultsTable MakeTable(const SweepSpec& sweep, const Shard& shard,
                       const std::vector<CaseResult>& results);

// summary.json's content
nlohmann::ordered_json Summary(const ResultsTable& table);

// writes results.csv and summary.json into `dir` (which must exist)
void WriteTable(const std::filesystem::path& dir, const ResultsTable& table);

// reads a folder WriteTable wrote; throws InputError naming the file (and the line,
// case and column) and what is wrong
ResultsTable ReadTable(const std::filesystem::path& dir);

}  // namespace pneumarm::sweep
