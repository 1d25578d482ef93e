#pragma once
// The output of a sweep or of one shard of it, a folder with two files:
//  - results.csv: a header (index, the parameter paths, the metrics, error) and one row
//    per case in index order: its values as written into the YAML, its metrics (%.9g,
//    empty when undefined or failed) and its error (quoted, empty when it ran)
//  - summary.json: the sweep's name, spec hash and design, the shard, the counts of
//    cases, failed cases and, per metric, count/min/mean/max over the cases that ran,
//    computed from the cells of results.csv (so a gathered table summarises the same)
// Nothing in either depends on the machine, the threads or the time of the run.

#include <cstddef>
#include <filesystem>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

#include "pneumarm/sweep/sweep_runner.hpp"
#include "pneumarm/sweep/sweep_spec.hpp"

namespace pneumarm::sweep {

// the metric columns of results.csv, in order
const std::vector<std::string>& MetricColumns();

struct ResultsTable {
  std::string sweep;        // SweepSpec::name
  std::string hash;         // SweepSpec::hash
  std::string design;       // DesignName()
  std::size_t total_cases = 0;  // of the whole sweep
  Shard shard;                  // {1, 1}: the whole sweep
  // a job array task's shard: the cases it claimed (any of the sweep's), not the slice
  // i % N; summary.json's shard says "cases": "claimed"
  bool claimed = false;
  std::vector<std::string> header;           // results.csv's columns
  std::vector<std::size_t> indices;          // per row: the case index
  std::vector<std::string> lines;            // per row: its record of results.csv as
                                             // written (an error may span lines)
};

// the table of `results` (cases of `shard` of `sweep`, in index order)
ResultsTable MakeTable(const SweepSpec& sweep, const Shard& shard,
                       const std::vector<CaseResult>& results);

// summary.json's content
nlohmann::ordered_json Summary(const ResultsTable& table);

// writes results.csv and summary.json into `dir` (which must exist)
void WriteTable(const std::filesystem::path& dir, const ResultsTable& table);

// one row of a results table, read from its record
struct ResultRow {
  std::vector<std::string> cells;  // before its error: index, values, metrics (as text)
  bool ran = false;                // its error cell is empty
};

// row `row` of `table`
ResultRow RowOf(const ResultsTable& table, std::size_t row);

// reads a folder WriteTable wrote; throws InputError naming the file and what is wrong
ResultsTable ReadTable(const std::filesystem::path& dir);

}  // namespace pneumarm::sweep
