#pragma once

#include <cstdint>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace sonar::eval {

/// Shard K of N (1-based): a deterministic part of a run's episodes (or walks) chosen by id,
/// so any scheduler can run any shard anywhere and the shards together are the whole run.
struct Shard {
  int index = 1;
  int count = 1;
  bool sharded() const { return count > 1; }
  std::string text() const { return std::to_string(index) + "/" + std::to_string(count); }
};

/// Parses "K/N" (1 <= K <= N); throws core::InputError naming `flag` otherwise.
Shard parseShard(const std::string& text, const std::string& flag = "--shard");

/// FNV-1a hash of an id; episodeSeed and the shard partition both use it.
std::uint64_t hashId(const std::string& id);

/// Whether the item with this id (an episode id, a walk's "house:run") belongs to `shard`:
/// hashId(id) mod N == K - 1.
bool inShard(const std::string& id, const Shard& shard);

struct MergeOptions {
  std::vector<std::string> run_dirs;  ///< Shard folders of one `sonar eval` (or one ablate row).
  std::string out_dir;
  bool allow_partial = false;  ///< Write what there is although shards or episodes are missing.
  bool check_only = false;     ///< Check (and throw) as usual, but write nothing.
};

/// What a merge found and wrote.
struct MergeReport {
  int episodes = 0;                           ///< Written to the merged episodes.jsonl.
  std::vector<std::string> missing_shards;    ///< "K/N" of shards not given.
  std::vector<std::string> missing_episodes;  ///< Episode ids no given shard finished.
  nlohmann::json summary;                     ///< The merged summary.json (not with check_only).
};

/// `sonar merge`: checks the folders are shards of one run (their run.json equal but for the
/// shard, every shard once), refuses an episode finished in two shards, and writes out_dir's
/// run.json, episodes.jsonl (in the order a single `--jobs 1` run writes it), summary.json,
/// summary.md and summary.html as one unsharded run would. Missing shards or episodes throw
/// core::InputError listing them unless allow_partial (then the report lists them and the
/// summary says complete: false). Nothing is written when it throws.
MergeReport mergeShards(const MergeOptions& options);

}  // namespace sonar::eval
