#include "sonar/eval/runner.hpp"

#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <map>
#include <mutex>
#include <optional>
#include <set>
#include <sstream>
#include <thread>

#include "sonar/core/categories.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/eval/report.hpp"
#include "sonar/sim/scene_io.hpp"

namespace sonar::eval {

namespace fs = std::filesystem;

namespace {

std::atomic<bool> g_stop_requested{false};

// Reads finished episodes; a torn last line (killed mid-write) is cut off the file.
std::vector<EpisodeResult> readFinished(const std::string& path) {
  std::vector<EpisodeResult> results;
  std::ifstream in(path, std::ios::binary);
  if (!in) return results;
  std::string line, kept;
  bool torn = false;
  while (std::getline(in, line)) {
    if (in.eof()) {  // no newline after it: written only in part
      torn = true;
      break;
    }
    results.push_back(resultFromLine(line, path, static_cast<int>(results.size()) + 1,
                                     "; remove the file or run without --resume"));
    kept += line + "\n";
  }
  if (torn || (!line.empty() && !in.eof())) core::writeFileAtomic(path, kept);
  return results;
}

std::string formatDuration(double seconds) {
  const int s = static_cast<int>(seconds + 0.5);
  std::ostringstream os;
  if (s >= 3600) os << s / 3600 << "h";
  if (s >= 60) os << (s / 60) % 60 << "m";
  os << s % 60 << "s";
  return os.str();
}

// What decides a run's episode results: a resumed run must have the same.
// A shard's run.json also records which shard it is and its episodes ([dataset index, id]).
nlohmann::json runIdentity(const EpisodeDataset& dataset, const RunnerConfig& config,
                           const std::vector<std::size_t>& selected) {
  nlohmann::json id = {{"agent", config.agent_name},   {"disabled", config.disabled},
                       {"seed", config.seed},          {"max_steps", config.max_steps},
                       {"dataset_info", dataset.info}, {"agent_config", config.agent_config}};
  if (config.shard.sharded()) {
    nlohmann::json episodes = nlohmann::json::array();
    for (std::size_t i : selected) episodes.push_back({i, dataset.episodes[i].episode_id});
    id["shard"] = {{"index", config.shard.index},
                   {"count", config.shard.count},
                   {"max_episodes", config.max_episodes},
                   {"episodes", episodes}};
  }
  return id;
}

// Refuses to resume into a folder whose finished episodes came from a different run.
void checkSameRun(const std::string& path, const nlohmann::json& identity) {
  const nlohmann::json stored = core::readJsonFile(path);
  const std::string key = firstDifference(stored, identity);
  if (key.empty()) return;
  throw core::InputError(path, key,
                         "the finished episodes here were run with other settings; use a new "
                         "--out or run without --resume");
}

}  // namespace

std::string firstDifference(const nlohmann::json& a, const nlohmann::json& b,
                            const std::string& prefix) {
  if (a.is_object() && b.is_object()) {
    std::set<std::string> keys;
    for (const auto& [k, v] : a.items()) keys.insert(k);
    for (const auto& [k, v] : b.items()) keys.insert(k);
    for (const auto& k : keys) {
      const std::string key = prefix.empty() ? k : prefix + "." + k;
      if (!a.contains(k) || !b.contains(k)) return key;
      const std::string d = firstDifference(a[k], b[k], key);
      if (!d.empty()) return d;
    }
    return "";
  }
  return a == b ? "" : (prefix.empty() ? "run" : prefix);
}

void requestStop() { g_stop_requested.store(true); }
void clearStopRequest() { g_stop_requested.store(false); }

EpisodeRules episodeRules(const RunnerConfig& config) {
  EpisodeRules rules;
  rules.seed = config.seed;
  rules.max_steps = config.max_steps;
  rules.target_seen_min_pixels = config.target_seen_min_pixels;
  rules.stuck_window_steps = config.stuck_window_steps;
  rules.stuck_radius_m = config.stuck_radius_m;
  return rules;
}

std::uint64_t episodeSeed(std::uint64_t run_seed, const std::string& episode_id) {
  return core::mixSeed(run_seed, hashId(episode_id));
}

void sortCanonically(std::vector<EpisodeResult>& results,
                     const std::function<std::size_t(const std::string&)>& index) {
  std::sort(results.begin(), results.end(), [&](const EpisodeResult& a, const EpisodeResult& b) {
    if (a.scene_id != b.scene_id) return a.scene_id < b.scene_id;
    return index(a.episode_id) < index(b.episode_id);
  });
}

nlohmann::json writeRunSummary(const std::string& out_dir,
                               const std::vector<EpisodeResult>& results,
                               const nlohmann::json& identity, bool complete) {
  nlohmann::json summary = summarize(results, identity.at("agent").get<std::string>(),
                                     identity.at("disabled").get<std::vector<std::string>>());
  summary["complete"] = complete;
  summary["seed"] = identity.at("seed");
  summary["max_steps"] = identity.at("max_steps");
  summary["dataset_info"] = identity.at("dataset_info");
  if (!identity.at("agent_config").is_null()) summary["agent_config"] = identity.at("agent_config");
  core::writeFileAtomic((fs::path(out_dir) / "summary.json").string(), summary.dump(2) + "\n");
  core::writeFileAtomic((fs::path(out_dir) / "summary.md").string(), summaryMarkdown(summary));
  core::writeFileAtomic((fs::path(out_dir) / "summary.html").string(),
                        summaryHtml(summary, results, out_dir));
  return summary;
}

namespace {

// One episode with a worker's simulator and agent; nullopt when a stop was requested midway
// (an unfinished episode is not recorded).
std::optional<EpisodeResult> playEpisode(const Episode& ep, SceneCache& cache, sim::Simulator& sim,
                                         policy::Agent& agent, Privileged& privileged,
                                         const RunnerConfig& config) {
  EpisodeSession session(ep, cache, sim, episodeRules(config));
  privileged.goal_distance = &session.goalDistance();
  agent.reset(session.goal(), session.agentSeed());
  std::unique_ptr<EpisodeObserver> observer =
      config.observer ? config.observer(ep, session.assets().scene, *session.assets().nav)
                      : nullptr;
  while (!session.done()) {
    if (g_stop_requested.load()) return std::nullopt;
    const core::Action action = agent.act(session.observation());
    if (observer) observer->onStep(session.observation(), agent, action, sim);
    session.step(action);
  }
  EpisodeResult r = session.result(agent.episodeInfo());
  if (observer) observer->onEnd(r, session.trail());
  return r;
}

// A worker's simulator and agent.
struct Worker {
  sim::Simulator sim;
  Privileged privileged;
  std::unique_ptr<policy::Agent> agent;
  Worker(const RunnerConfig& config, const AgentFactory& factory)
      : sim([&] {
          sim::SimulatorConfig c = config.simulator;
          c.renderer.threads = std::max(1, c.renderer.threads / config.jobs);
          return c;
        }()) {
    privileged.simulator = &sim;
    agent = factory(privileged);
    // RGB is shaded only for a reader: the agent's perception or an observer (videos).
    sim.setRgb(static_cast<bool>(config.observer) || agent->usesRgb());
  }
};

void checkRunFlags(const RunnerConfig& config) {
  if (config.jobs < 1) throw core::InputError("--jobs", "", "expected a positive integer");
  if (config.max_steps < 1)
    throw core::InputError("--max-steps", "", "expected a positive integer");
}

}  // namespace

RunOutcome runEvaluation(const EpisodeDataset& dataset, const AgentFactory& factory,
                         const RunnerConfig& config) {
  checkRunFlags(config);
  fs::create_directories(config.out_dir);
  const std::string results_path = (fs::path(config.out_dir) / "episodes.jsonl").string();

  const std::size_t limit =
      config.max_episodes > 0 ? std::min<std::size_t>(config.max_episodes, dataset.episodes.size())
                              : dataset.episodes.size();
  std::vector<std::size_t> selected_index;
  for (std::size_t i = 0; i < limit; ++i) {
    if (inShard(dataset.episodes[i].episode_id, config.shard)) selected_index.push_back(i);
  }
  const std::string run_path = (fs::path(config.out_dir) / "run.json").string();
  const nlohmann::json identity = runIdentity(dataset, config, selected_index);
  std::vector<EpisodeResult> results;
  if (config.resume) {
    // A folder from before run.json existed cannot be checked; it is taken as it is.
    if (fs::exists(run_path)) checkSameRun(run_path, identity);
    results = readFinished(results_path);
  } else {
    core::writeFileAtomic(results_path, "");
  }
  core::writeFileAtomic(run_path, identity.dump(2) + "\n");
  std::set<std::string> done;
  for (const auto& r : results) done.insert(r.episode_id);

  std::vector<std::size_t> pending;  // dataset indices
  std::set<std::string> selected;
  for (std::size_t i : selected_index) {
    selected.insert(dataset.episodes[i].episode_id);
    if (!done.count(dataset.episodes[i].episode_id)) pending.push_back(i);
  }
  // Episodes of one scene run together so workers reuse their renderer.
  std::stable_sort(pending.begin(), pending.end(), [&](std::size_t a, std::size_t b) {
    return dataset.episodes[a].scene_id < dataset.episodes[b].scene_id;
  });

  SceneCache cache(dataset, config.simulator.body);
  std::ofstream out(results_path, std::ios::app | std::ios::binary);
  if (!out) throw core::InputError(results_path, "", "cannot append");
  std::mutex out_mutex;
  std::atomic<std::size_t> next{0};
  std::atomic<int> finished{0};
  std::exception_ptr failure;
  const auto t0 = std::chrono::steady_clock::now();
  const bool show_progress = config.progress && ::isatty(STDERR_FILENO);
  double sum_success = 0, sum_spl = 0;

  // Records a finished episode's line (from a local worker or a remote one).
  auto record = [&](const EpisodeResult& r, const std::string& line) {
    std::lock_guard<std::mutex> lock(out_mutex);
    out << line << "\n";
    out.flush();
    results.push_back(r);
    const int n = ++finished;
    sum_success += r.scores.success;
    sum_spl += r.scores.spl;
    if (show_progress) {
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      const double eta = elapsed / n * (static_cast<double>(pending.size()) - n);
      std::fprintf(stderr, "\r%s: %zu/%zu episodes  SR %.3f  SPL %.3f  ETA %s   ",
                   config.agent_name.c_str(), done.size() + n, selected.size(), sum_success / n,
                   sum_spl / n, formatDuration(eta).c_str());
    }
  };
  auto worker = [&]() {
    try {
      Worker w(config, factory);
      while (!g_stop_requested.load()) {
        const std::size_t index = next.fetch_add(1);
        if (index >= pending.size()) break;
        const auto r = playEpisode(dataset.episodes[pending[index]], cache, w.sim, *w.agent,
                                   w.privileged, config);
        if (!r) break;
        record(*r, resultToJson(*r).dump());
      }
    } catch (...) {
      std::lock_guard<std::mutex> lock(out_mutex);
      if (!failure) failure = std::current_exception();
      requestStop();
    }
  };
  std::vector<std::thread> threads;
  if (config.remote) {
    // Local workers in threads; this thread serves the remote ones from the same queue.
    for (int j = 0; j < config.jobs; ++j) threads.emplace_back(worker);
    try {
      config.remote->serve(
          [&](std::size_t n) {
            std::vector<std::size_t> block;
            if (g_stop_requested.load()) return block;
            for (std::size_t k = 0; k < n; ++k) {
              const std::size_t index = next.fetch_add(1);
              if (index >= pending.size()) break;
              block.push_back(pending[index]);
            }
            return block;
          },
          [&](const std::string& line) {
            record(resultFromLine(line, "a remote worker's result", 1), line);
          });
    } catch (...) {
      std::lock_guard<std::mutex> lock(out_mutex);
      if (!failure) failure = std::current_exception();
      requestStop();
    }
  } else {
    for (int j = 1; j < config.jobs; ++j) threads.emplace_back(worker);
    worker();
  }
  for (auto& t : threads) t.join();
  if (show_progress) std::fprintf(stderr, "\n");
  out.close();
  if (failure) std::rethrow_exception(failure);

  RunOutcome outcome;
  outcome.episodes_run = finished.load();
  outcome.interrupted = g_stop_requested.load();
  std::vector<EpisodeResult> chosen;
  for (const auto& r : results) {
    if (selected.count(r.episode_id)) chosen.push_back(r);
  }
  if (config.canonical_order && !outcome.interrupted) {
    // Lines in the order a single-worker run writes them, whoever finished first.
    std::map<std::string, std::size_t> index_of;
    for (std::size_t i = 0; i < dataset.episodes.size(); ++i)
      index_of[dataset.episodes[i].episode_id] = i;
    std::vector<EpisodeResult> all = results;
    sortCanonically(all, [&](const std::string& id) {
      const auto it = index_of.find(id);
      return it == index_of.end() ? dataset.episodes.size() : it->second;
    });
    std::string jsonl;
    for (const auto& r : all) jsonl += resultToJson(r).dump() + "\n";
    core::writeFileAtomic(results_path, jsonl);
  }
  outcome.summary = writeRunSummary(config.out_dir, chosen, identity,
                                    !outcome.interrupted && chosen.size() == selected.size());
  return outcome;
}

void runRemoteWorker(const EpisodeDataset& dataset, const AgentFactory& factory,
                     const RunnerConfig& config,
                     const std::function<std::vector<std::size_t>()>& request,
                     const std::function<void(const std::string&)>& send) {
  checkRunFlags(config);
  SceneCache cache(dataset, config.simulator.body);
  Worker w(config, factory);
  while (!g_stop_requested.load()) {
    const std::vector<std::size_t> block = request();
    if (block.empty()) return;
    for (std::size_t i : block) {
      if (i >= dataset.episodes.size())
        throw core::InputError("mpi", "block", "episode index out of range");
      const auto r = playEpisode(dataset.episodes[i], cache, w.sim, *w.agent, w.privileged, config);
      if (!r) return;
      send(resultToJson(*r).dump());
    }
  }
}

}  // namespace sonar::eval
