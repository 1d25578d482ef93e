#include "pneumarm/sweep/gather.hpp"

#include <algorithm>
#include <map>
#include <string>

#include "pneumarm/input_error.hpp"

namespace pneumarm::sweep {
namespace {

std::string SliceName(const Shard& s) {
  return std::to_string(s.index) + "/" + std::to_string(s.count);
}

}  // namespace

ResultsTable GatherShards(const std::vector<std::filesystem::path>& dirs) {
  if (dirs.empty()) throw InputError("gather: no shard folders given");
  std::vector<ResultsTable> shards;
  for (const std::filesystem::path& dir : dirs) shards.push_back(ReadTable(dir));
  const ResultsTable& first = shards.front();
  std::map<std::size_t, std::size_t> by_slice;  // K -> position in dirs
  for (std::size_t i = 0; i < shards.size(); ++i) {
    const ResultsTable& s = shards[i];
    const std::string where = dirs[i].string() + ": shard " + SliceName(s.shard) + " of '" +
                              s.sweep + "' (spec hash " + s.hash + ")";
    if (s.hash != first.hash || s.header != first.header || s.total_cases != first.total_cases ||
        s.sweep != first.sweep || s.design != first.design) {
      throw InputError(where + " is not of the same sweep as " + dirs[0].string() + " ('" +
                       first.sweep + "', spec hash " + first.hash + ")");
    }
    if (s.shard.count != first.shard.count) {
      throw InputError(where + " cuts the sweep into other slices than " + dirs[0].string() +
                       " (" + SliceName(first.shard) + ")");
    }
    const auto [it, fresh] = by_slice.emplace(s.shard.index, i);
    if (!fresh) {
      throw InputError(where + " is the same slice as " + dirs[it->second].string());
    }
    if (s.claimed != first.claimed) {
      throw InputError(where + (s.claimed ? " holds claimed cases" : " is a slice") + ", " +
                       dirs[0].string() + (first.claimed ? " claimed cases" : " a slice"));
    }
    std::vector<std::size_t> indices;
    for (const ResultRow& row : s.rows) indices.push_back(row.index);
    if (!s.claimed && indices != ShardCases(s.total_cases, s.shard)) {
      throw InputError(where + ": its results.csv does not hold exactly the cases of its slice");
    }
  }
  std::string missing;
  for (std::size_t k = 1; k <= first.shard.count; ++k) {
    if (by_slice.count(k) == 0) missing += (missing.empty() ? "" : ", ") + std::to_string(k);
  }
  if (!missing.empty()) {
    throw InputError("gather: shards " + missing + " of " + std::to_string(first.shard.count) +
                     " of '" + first.sweep + "' are missing");
  }
  if (first.claimed) {
    // a job array's tasks claimed the cases: together they must hold each once
    std::vector<std::size_t> holder(first.total_cases, dirs.size());
    for (std::size_t i = 0; i < shards.size(); ++i) {
      for (const ResultRow& row : shards[i].rows) {
        const std::size_t index = row.index;
        if (index >= first.total_cases) {
          throw InputError(dirs[i].string() + ": holds case " + std::to_string(index) +
                           " of a sweep of " + std::to_string(first.total_cases));
        }
        if (holder[index] != dirs.size()) {
          throw InputError(dirs[i].string() + ": case " + std::to_string(index) +
                           " is in " + dirs[holder[index]].string() + " too");
        }
        holder[index] = i;
      }
    }
    for (std::size_t index = 0; index < holder.size(); ++index) {
      if (holder[index] == dirs.size()) {
        throw InputError("gather: case " + std::to_string(index) + " of '" + first.sweep +
                         "' is in none of the shards");
      }
    }
  }
  ResultsTable all = first;
  all.shard = Shard{};
  all.claimed = false;
  all.rows.clear();
  for (const ResultsTable& s : shards) all.rows.insert(all.rows.end(), s.rows.begin(), s.rows.end());
  std::stable_sort(all.rows.begin(), all.rows.end(),
                   [](const ResultRow& a, const ResultRow& b) { return a.index < b.index; });
  return all;
}

}  // namespace pneumarm::sweep
