// `sonar bench all`: every timing of docs/performance.md in one run and one JSON, with the
// render's reference figure (Embree alone on the same rays) and an evaluation's throughput.

#include <unistd.h>

#include <chrono>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <memory>

#include "apps/sonar/benches.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/runner.hpp"
#include "sonar/eval/sharding.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

namespace {

struct AllOptions {
  std::string out, compare, profile = "default";
  bool quick = false;
  int jobs = 2;
};

/// Throughput of `sonar eval` with the SONAR agent on shard 1/11 of the profile's mini
/// validation split (about 20 episodes of several houses), `jobs` workers.
nlohmann::json evalBench(const AllOptions& o, const fs::path& temp) {
  const std::string split = o.profile == "default" ? "val_mini" : "val_hard_mini";
  eval::SplitSpec spec = eval::splitSpec(split);
  if (o.quick) spec.house_seeds.resize(2);
  // Written and read back as `sonar eval` reads it: the file's rounding of the start poses
  // decides the episodes, so the same split gives the same steps as `sonar eval --shard 1/11`.
  const std::string file = (temp / "dataset" / (split + ".json.gz")).string();
  eval::saveDataset(eval::makeSplit(spec, (temp / "dataset").string(), {}), file);
  const eval::EpisodeDataset ds = eval::loadDataset(file);
  AgentOptions agent;
  applyDatasetDefaults(ds.info, agent);
  const AgentSetup setup = makeAgent(agent);
  eval::RunnerConfig config;
  config.out_dir = (temp / "eval").string();
  config.agent_name = "sonar";
  config.jobs = o.jobs;
  config.progress = false;
  config.agent_config = setup.run_config;
  config.shard = eval::parseShard("1/11");
  if (o.quick) config.max_steps = 60;
  const auto t0 = std::chrono::steady_clock::now();
  const eval::RunOutcome outcome = eval::runEvaluation(ds, setup.factory, config);
  const double seconds =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  long steps = 0;
  std::ifstream in(fs::path(config.out_dir) / "episodes.jsonl");
  for (std::string line; std::getline(in, line);) {
    steps += core::parseJsonText(line, "episodes.jsonl").at("steps").get<long>();
  }
  nlohmann::json j;
  j["split"] = split;
  j["shard"] = config.shard.text();
  j["agent"] = "sonar";
  j["jobs"] = o.jobs;
  j["episodes"] = outcome.episodes_run;
  j["steps"] = steps;
  j["seconds"] = seconds;
  j["episodes_per_hour"] = 3600.0 * outcome.episodes_run / seconds;
  j["steps_per_s"] = steps / seconds;
  j["success"] = outcome.summary.value("success", 0.0);
  return j;
}

/// Prints, for every number present in both runs, the old and new value and new / old.
void printComparison(const nlohmann::json& now, const nlohmann::json& old,
                     const std::string& old_path) {
  std::cout << "\ncompared with " << old_path << " (ratio = this run / that run)\n";
  std::printf("%-44s %12s %12s %8s\n", "key", "old", "new", "ratio");
  for (auto section = now.begin(); section != now.end(); ++section) {
    if (!section->is_object() || !old.contains(section.key())) continue;
    const nlohmann::json& before = old.at(section.key());
    for (auto it = section->begin(); it != section->end(); ++it) {
      if (!it->is_number() || !before.contains(it.key()) || !before.at(it.key()).is_number())
        continue;
      const double a = before.at(it.key()).get<double>(), b = it->get<double>();
      const std::string key = section.key() + "." + it.key();
      if (a != 0.0) {
        std::printf("%-44s %12.4g %12.4g %8.3f\n", key.c_str(), a, b, b / a);
      } else {
        std::printf("%-44s %12.4g %12.4g %8s\n", key.c_str(), a, b, "-");
      }
    }
  }
}

}  // namespace

void addBenchAll(CLI::App& bench, Action& action) {
  auto o = std::make_shared<AllOptions>();
  CLI::App* cmd = bench.add_subcommand(
      "all",
      "Render (with Embree alone on the same rays), map, TPM, agent step and a fixed "
      "evaluation's throughput in one run and one JSON");
  cmd->add_option("--out", o->out, "Write the JSON here")->required();
  cmd->add_option("--profile", o->profile,
                  "Houses: default or mp3d (the hard benchmark's generator)");
  cmd->add_option("--compare", o->compare,
                  "An earlier run's JSON: print every figure's ratio to it");
  cmd->add_option("--jobs", o->jobs, "Evaluation workers (default 2)");
  cmd->add_flag("--quick", o->quick, "A small fraction of the work (a smoke test, not a figure)");
  cmd->callback([o, &action] {
    action = [o] {
      requireParentDir(o->out, "--out");
      if (o->profile != "default" && o->profile != "mp3d")
        throw core::InputError("--profile", "", "expected default or mp3d");
      if (o->jobs < 1) throw core::InputError("--jobs", "", "expected a positive integer");
      // Read the old run first: a bad file fails before minutes of timing.
      nlohmann::json old;
      if (!o->compare.empty()) old = core::readJsonFile(o->compare);
      const fs::path temp =
          fs::temp_directory_path() / ("sonar_bench_all_" + std::to_string(::getpid()));
      nlohmann::json j;
      try {
        RenderBenchOptions render;
        render.profile = o->profile;
        MapBenchOptions map;
        map.profile = o->profile;
        StepBenchOptions step;
        step.profile = o->profile;
        int tpm_frames = 200;
        if (o->quick) {
          render.frames = map.frames = 10;
          render.houses = map.houses = 1;
          step.episodes = 1;
          step.max_steps = 20;
          tpm_frames = 5;
        }
        j["render"] = renderBench(render);
        j["map"] = mapBench(map);
        j["tpm"] = tpmBench(defaultTpmCheckpoint(), tpm_frames);
        j["step"] = stepBench(step);
        j["eval"] = evalBench(*o, temp);
        j["profile"] = o->profile;
        j["quick"] = o->quick;
      } catch (...) {
        fs::remove_all(temp);
        throw;
      }
      fs::remove_all(temp);
      emitJson(j, o->out);
      if (!o->compare.empty()) printComparison(j, old, o->compare);
      return 0;
    };
  });
}

}  // namespace sonar::apps
