#pragma once
// Gathering the shards of a sweep (`--shard K/N` outputs, results_table.hpp) into the
// table of the whole sweep, the same byte for byte as an unsharded run's.

#include <filesystem>
#include <vector>

#include "pneumarm/sweep/results_table.hpp"

namespace pneumarm::sweep {

// reads the shard folders and merges them (ReadTable refuses a row that does not match
// its hash in its summary.json: edited, or another case's); throws InputError naming the folder when
// one is of another sweep (spec hash, columns, case count or N differ), two are the
// same slice, a slice is missing, or a slice's rows are not its cases; shards of cases
// claimed by a job array's tasks (ResultsTable::claimed, all or none) must together hold
// every case exactly once
ResultsTable GatherShards(const std::vector<std::filesystem::path>& dirs);

}  // namespace pneumarm::sweep
