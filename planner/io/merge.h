#pragma once
// Joining shard files (rcap-plan --shard, rcap-evaluate --shard) into the file the unsharded run would
// have written (docs/SCALE.md).

#include <cstdint>
#include <string>
#include <vector>

namespace rcap {

struct MergeSummary {
  std::string kind;         ///< "plans" or "outcomes"
  std::int64_t shards = 0;  ///< N
  std::int64_t items = 0;   ///< trajectories or executions in the merged file
};

/// Merges the N shard files `inputs` (any order) of one run into `out`, written atomically (OUT.tmp,
/// then rename). Refuses, naming the file: a file that is neither kind, kinds mixed, shards of other
/// runs (a differing input, setting or version: the field is named), a shard given twice, a missing
/// shard, and files whose shard counts differ. Throws std::runtime_error.
MergeSummary MergeShardFiles(const std::vector<std::string>& inputs, const std::string& out,
                             const std::string& command_line);

}  // namespace rcap
