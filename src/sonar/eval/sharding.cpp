#include "sonar/eval/sharding.hpp"

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/eval/metrics.hpp"
#include "sonar/eval/runner.hpp"

namespace sonar::eval {

namespace fs = std::filesystem;

Shard parseShard(const std::string& text, const std::string& flag) {
  const auto slash = text.find('/');
  Shard s;
  try {
    if (slash == std::string::npos) throw std::invalid_argument("no slash");
    std::size_t used_k = 0, used_n = 0;
    s.index = std::stoi(text.substr(0, slash), &used_k);
    s.count = std::stoi(text.substr(slash + 1), &used_n);
    if (used_k != slash || used_n != text.size() - slash - 1) throw std::invalid_argument("junk");
  } catch (const std::exception&) {
    throw core::InputError(flag, "", "expected K/N (e.g. 2/8), got '" + text + "'");
  }
  if (s.count < 1 || s.index < 1 || s.index > s.count)
    throw core::InputError(flag, "", "expected 1 <= K <= N in K/N, got '" + text + "'");
  return s;
}

std::uint64_t hashId(const std::string& id) {
  std::uint64_t h = 1469598103934665603ULL;  // FNV-1a
  for (unsigned char c : id) {
    h ^= c;
    h *= 1099511628211ULL;
  }
  return h;
}

bool inShard(const std::string& id, const Shard& shard) {
  return !shard.sharded() || hashId(id) % static_cast<std::uint64_t>(shard.count) ==
                                 static_cast<std::uint64_t>(shard.index - 1);
}

namespace {

struct ShardRun {
  std::string dir;
  nlohmann::json identity;  // run.json without "shard"
  Shard shard;
  std::vector<std::pair<std::size_t, std::string>> expected;  // [dataset index, id]
};

ShardRun readShardRun(const std::string& dir) {
  const std::string path = (fs::path(dir) / "run.json").string();
  if (!fs::exists(path)) throw core::InputError(path, "", "not a run folder (no run.json)");
  ShardRun run;
  run.dir = dir;
  run.identity = core::readJsonFile(path);
  if (!run.identity.is_object() || !run.identity.contains("shard"))
    throw core::InputError(path, "shard", "not a shard (run without --shard)");
  const nlohmann::json s = run.identity["shard"];
  try {
    // Integers through JsonReader: a float such as 1e30 would not convert to an int.
    run.shard.index = core::JsonReader(s.at("index"), path, "shard.index").integer();
    run.shard.count = core::JsonReader(s.at("count"), path, "shard.count").integer();
    for (const auto& e : s.at("episodes")) {
      const int index = core::JsonReader(e.at(0), path, "shard.episodes").integer();
      if (index < 0) throw core::InputError(path, "shard.episodes", "negative dataset index");
      run.expected.emplace_back(static_cast<std::size_t>(index), e.at(1).get<std::string>());
    }
  } catch (const nlohmann::json::exception&) {
    throw core::InputError(path, "shard", "expected index, count and episodes");
  }
  if (run.shard.count < 1 || run.shard.index < 1 || run.shard.index > run.shard.count)
    throw core::InputError(path, "shard.index", "outside 1..count");
  run.identity["shard"].erase("index");
  run.identity["shard"].erase("episodes");
  return run;
}

}  // namespace

MergeReport mergeShards(const MergeOptions& options) {
  if (options.run_dirs.empty()) throw core::InputError("merge", "", "no shard folders given");
  std::vector<ShardRun> runs;
  for (const auto& dir : options.run_dirs) runs.push_back(readShardRun(dir));
  const ShardRun& first = runs.front();
  std::map<int, std::string> by_index;
  for (const ShardRun& r : runs) {
    const std::string key = firstDifference(first.identity, r.identity);
    if (!key.empty()) {
      throw core::InputError((fs::path(r.dir) / "run.json").string(), key,
                             "not a shard of the same run as " + first.dir);
    }
    if (!by_index.emplace(r.shard.index, r.dir).second) {
      throw core::InputError(
          r.dir, "shard",
          "shard " + r.shard.text() + " given twice (also " + by_index[r.shard.index] + ")");
    }
  }
  MergeReport report;
  const int count = first.shard.count;
  for (int k = 1; k <= count; ++k) {
    if (!by_index.count(k))
      report.missing_shards.push_back(std::to_string(k) + "/" + std::to_string(count));
  }

  // Every finished episode once, from the shard that owns it.
  std::map<std::string, std::size_t> index_of;  // expected episode -> dataset index
  std::map<std::string, std::string> owner;     // episode -> shard folder that holds it
  std::vector<EpisodeResult> results;
  std::map<std::string, std::string> line_of;
  for (const ShardRun& r : runs) {
    std::set<std::string> mine;
    for (const auto& [i, id] : r.expected) {
      index_of[id] = i;
      mine.insert(id);
    }
    const std::string path = (fs::path(r.dir) / "episodes.jsonl").string();
    std::ifstream in(path, std::ios::binary);
    if (!in) throw core::InputError(path, "", "cannot read");
    std::string line;
    for (int number = 1; std::getline(in, line); ++number) {
      if (line.empty()) continue;
      EpisodeResult e = resultFromLine(line, path, number);
      if (!mine.count(e.episode_id)) {
        throw core::InputError(
            path, "line " + std::to_string(number),
            "episode '" + e.episode_id + "' is not one of shard " + r.shard.text() + "'s");
      }
      const auto [it, fresh] = owner.emplace(e.episode_id, r.dir);
      if (!fresh) {
        throw core::InputError(path, "line " + std::to_string(number),
                               "episode '" + e.episode_id + "' is also in " + it->second);
      }
      line_of[e.episode_id] = line;
      results.push_back(std::move(e));
    }
  }
  for (const auto& [id, i] : index_of) {
    if (!owner.count(id)) report.missing_episodes.push_back(id);
  }
  std::sort(report.missing_episodes.begin(), report.missing_episodes.end(),
            [&](const std::string& a, const std::string& b) { return index_of[a] < index_of[b]; });
  const bool complete = report.missing_shards.empty() && report.missing_episodes.empty();
  if (!complete && !options.allow_partial) {
    std::string what;
    if (!report.missing_shards.empty()) {
      what = "missing shard";
      for (const auto& s : report.missing_shards) what += " " + s;
    }
    if (!report.missing_episodes.empty()) {
      what += std::string(what.empty() ? "" : "; ") +
              std::to_string(report.missing_episodes.size()) + " unfinished episode(s):";
      for (std::size_t i = 0; i < report.missing_episodes.size() && i < 20; ++i)
        what += " " + report.missing_episodes[i];
      if (report.missing_episodes.size() > 20) what += " ...";
    }
    throw core::InputError(options.out_dir, "",
                           what +
                               " (run what is missing, --resume finishes a shard; or merge "
                               "with --allow-partial)");
  }

  report.episodes = static_cast<int>(results.size());
  if (options.check_only) return report;
  sortCanonically(results, [&](const std::string& id) { return index_of.at(id); });
  std::string jsonl;
  for (const EpisodeResult& r : results) jsonl += line_of[r.episode_id] + "\n";
  nlohmann::json identity = first.identity;
  identity.erase("shard");
  fs::create_directories(options.out_dir);
  core::writeFileAtomic((fs::path(options.out_dir) / "run.json").string(), identity.dump(2) + "\n");
  core::writeFileAtomic((fs::path(options.out_dir) / "episodes.jsonl").string(), jsonl);
  report.summary = writeRunSummary(options.out_dir, results, identity, complete);
  return report;
}

}  // namespace sonar::eval
