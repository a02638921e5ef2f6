#pragma once
// `fingerbench merge OUT IN...`: combines the databases of one sweep (shards of a cluster job
// array, or copies of a resumed run) into a new database. Refuses inputs of different plans and
// trials that disagree; a trial present in several inputs (same index and id) is kept once.
#include <cstddef>
#include <filesystem>
#include <span>

namespace fingerbench::bench {

struct MergeStats {
  std::size_t inputs = 0;
  std::size_t trials = 0;      // in the merged database
  std::size_t duplicates = 0;  // trials found in more than one input
  std::size_t plan_trials = 0;
};

// Writes OUT through a temporary file renamed at the end: OUT never exists half-merged. Throws
// if OUT exists, an input is missing or not a results database, or the plans differ.
MergeStats merge_databases(const std::filesystem::path& out,
                           std::span<const std::filesystem::path> inputs);

}  // namespace fingerbench::bench
