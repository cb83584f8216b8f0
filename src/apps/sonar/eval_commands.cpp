#include <csignal>
#include <filesystem>
#include <iostream>
#include <memory>
#include <sstream>

#include "apps/sonar/agent_factory.hpp"
#include "apps/sonar/commands.hpp"
#include "apps/sonar/distributed.hpp"
#include "apps/sonar/episode_recorder.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/eval/comparison.hpp"
#include "sonar/eval/dataset.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/dataset_stats.hpp"
#include "sonar/eval/runner.hpp"
#include "sonar/eval/sharding.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

namespace {

extern "C" void onInterrupt(int) { eval::requestStop(); }

std::vector<std::string> splitList(const std::string& text) {
  std::vector<std::string> out;
  std::stringstream ss(text);
  std::string item;
  while (std::getline(ss, item, ',')) {
    if (!item.empty()) out.push_back(item);
  }
  return out;
}

/// A run folder's episodes.jsonl, or the file itself.
std::string episodesFile(const std::string& run) {
  return fs::is_directory(run) ? (fs::path(run) / "episodes.jsonl").string() : run;
}

}  // namespace

void addEvalCommands(CLI::App& app, Action& action) {
  CLI::App* dataset =
      app.add_subcommand("dataset", "ObjectNav episode datasets (Habitat v1 layout)");
  dataset->require_subcommand(1);
  struct MakeOptions {
    std::string split, name, out;
    std::vector<std::string> scenes;
    int episodes_per_scene = 20;
  };
  auto mo = std::make_shared<MakeOptions>();
  CLI::App* make = dataset->add_subcommand(
      "make",
      "Generate a split, or episodes for scene files: DIR/scenes/*.json and DIR/<name>.json.gz");
  make->add_option("--split", mo->split,
                   "train, dev, val, val_mini (easy); train_hard, dev_hard, val_hard, "
                   "val_hard_mini (hard, docs/benchmark.md)");
  make->add_option("--scenes", mo->scenes, "Scene JSON files (instead of --split)");
  make->add_option("--episodes-per-scene", mo->episodes_per_scene,
                   "Episodes per scene with --scenes (default 20)");
  make->add_option("--name", mo->name, "Dataset name with --scenes (the file DIR/<name>.json.gz)");
  make->add_option("--out", mo->out, "Output folder")->required();
  make->callback([mo, &action] {
    action = [mo] {
      const bool scene_files = !mo->scenes.empty();
      if (scene_files == !mo->split.empty())
        throw core::InputError("--split", "", "give either --split or --scenes");
      if (scene_files && mo->name.empty())
        throw core::InputError("--name", "", "required with --scenes");
      if (!scene_files && (!mo->name.empty() || mo->episodes_per_scene != 20))
        throw core::InputError("--name", "", "--name and --episodes-per-scene need --scenes");
      if (mo->episodes_per_scene <= 0)
        throw core::InputError("--episodes-per-scene", "", "expected a positive number");
      if (mo->name.find_first_of("/\\") != std::string::npos)
        throw core::InputError("--name", "", "expected a plain name, not a path");
      auto progress = [](int i, int n) {
        std::cerr << "\rdataset: " << (i == n ? "done " : "") << i << "/" << n << std::flush;
      };
      fs::create_directories(mo->out);
      eval::EpisodeDataset ds;
      std::size_t houses = 0;
      if (scene_files) {
        ds = eval::makeSceneSet(
            mo->scenes, mo->name, mo->episodes_per_scene, mo->out, {},
            [](const std::string& path, const std::string& reason) {
              std::cerr << "\nskipped " << path << ": " << reason << "\n";
            },
            progress);
        houses = ds.info["scenes"].size();
      } else {
        const eval::SplitSpec spec = eval::splitSpec(mo->split);
        ds = eval::makeSplit(spec, mo->out, {}, progress);
        houses = spec.house_seeds.size();
      }
      std::cerr << "\n";
      const std::string name = scene_files ? mo->name : mo->split;
      if (ds.episodes.empty())
        throw core::InputError(scene_files ? "--scenes" : "--split", "",
                               "no episodes could be made");
      const std::string path = (fs::path(mo->out) / (name + ".json.gz")).string();
      eval::saveDataset(ds, path);
      std::size_t goals = 0;
      for (const auto& [key, list] : ds.goals_by_category) goals += list.size();
      std::cout << "wrote " << path << ": " << ds.episodes.size() << " episodes in " << houses
                << " houses, " << goals << " goal objects\n";
      return 0;
    };
  });

  auto stats_path = std::make_shared<std::string>();
  auto stats_out = std::make_shared<std::string>();
  CLI::App* stats = dataset->add_subcommand(
      "stats", "Episodes, scenes, categories, start distances, navigable area and rooms as JSON");
  stats->add_option("dataset", *stats_path, "Dataset (.json.gz)")->required();
  stats->add_option("--out", *stats_out, "Also write the JSON here");
  stats->callback([stats_path, stats_out, &action] {
    action = [stats_path, stats_out] {
      emitJson(eval::datasetStatistics(eval::loadDataset(*stats_path)), *stats_out);
      return 0;
    };
  });

  struct EvalOptions {
    std::string dataset, agent = "sonar", disable, out, video = "none";
    AgentOptions agent_flags;
    RunFlags run;
  };
  auto eo = std::make_shared<EvalOptions>();
  CLI::App* ev = app.add_subcommand(
      "eval", "Run an agent on episodes: episodes.jsonl, summary.json, summary.md");
  ev->add_option("--dataset", eo->dataset, "Episodes (.json.gz)")->required();
  ev->add_option("--agent", eo->agent, "sonar, frontier, fbe, oracle or random");
  ev->add_option("--disable", eo->disable,
                 "Comma list of SONAR components to disable (STL,MOL,TPM,VM; FLOORS: one map, "
                 "no floor changes, also for frontier and fbe)");
  addAgentFlags(*ev, eo->agent_flags);
  addRunFlags(*ev, eo->run);
  ev->add_option("--video", eo->video,
                 "none, failures or all: OUT/videos/<id>.mp4 and OUT/trajectories/<id>.png");
  ev->add_option("--out", eo->out, "Output folder")->required();
  ev->callback([eo, &action] {
    action = [eo] {
      eval::RunnerConfig config;
      config.out_dir = eo->out;
      config.agent_name = eo->agent;
      config.disabled = splitList(eo->disable);
      applyRunFlags(eo->run, config);
      AgentOptions agent = eo->agent_flags;
      agent.agent = eo->agent;
      agent.disabled = config.disabled;
      const EvalSetup prepared = setUpEval(agent, eo->dataset);
      const eval::EpisodeDataset& ds = prepared.dataset;
      const AgentSetup& setup = prepared.agent;
      config.agent_config = setup.run_config;
      RecorderOptions recorder;
      recorder.mode = videoModeFromName(eo->video, "--video");
      recorder.out_dir = eo->out;
      const auto recorder_stats = std::make_shared<RecorderStats>();
      config.observer = makeRecorder(recorder, recorder_stats);
      std::signal(SIGINT, onInterrupt);
      std::signal(SIGTERM, onInterrupt);
      const auto run = runDistributed(ds, setup.factory, config, eo->run.mpi, eo->run.mpi_block);
      if (!run) return 0;  // an MPI rank other than 0: rank 0 writes and reports
      const eval::RunOutcome& outcome = *run;
      const auto& s = outcome.summary;
      std::cout << eo->agent << ": " << s["episodes"].get<int>() << " episodes, SR "
                << s["success"].get<double>() << ", SPL " << s["spl"].get<double>() << ", SoftSPL "
                << s["soft_spl"].get<double>() << ", DTS " << s["dts"].get<double>() << " m; wrote "
                << eo->out << "/{episodes.jsonl,summary.json,summary.md,summary.html}\n";
      if (recorder.mode != VideoMode::kNone) {
        std::cout << "video: " << recorder_stats->videos.load() << " videos, "
                  << recorder_stats->frames.load() << " panels, "
                  << recorder_stats->microseconds.load() / 1000 << " ms on the agent's thread, "
                  << recorder_stats->encoder_microseconds.load() / 1000
                  << " ms drawing and encoding on the encoder's\n";
      }
      if (outcome.interrupted) {
        std::cerr << "interrupted: finished episodes are kept; rerun with --resume to continue\n";
        return 130;
      }
      return 0;
    };
  });

  auto merge_options = std::make_shared<eval::MergeOptions>();
  CLI::App* merge = app.add_subcommand(
      "merge", "Join the shard folders of one run (eval --shard K/N) into the single run's output");
  merge
      ->add_option("runs", merge_options->run_dirs,
                   "Shard folders (each with run.json, episodes.jsonl)")
      ->required();
  merge->add_option("--out", merge_options->out_dir, "Output folder")->required();
  merge->add_flag("--allow-partial", merge_options->allow_partial,
                  "Write what the shards hold although shards or episodes are missing");
  merge->callback([merge_options, &action] {
    action = [merge_options] {
      // Folders of `sonar ablate --shard`: every row, then the table.
      if (!merge_options->run_dirs.empty() &&
          fs::exists(fs::path(merge_options->run_dirs.front()) / "table.json") &&
          !fs::exists(fs::path(merge_options->run_dirs.front()) / "run.json"))
        return mergeAblation(*merge_options);
      const eval::MergeReport r = eval::mergeShards(*merge_options);
      std::cout << "merged " << merge_options->run_dirs.size() << " shards: " << r.episodes
                << " episodes into " << merge_options->out_dir << "\n";
      for (const auto& s : r.missing_shards) std::cout << "missing shard " << s << "\n";
      if (!r.missing_episodes.empty())
        std::cout << r.missing_episodes.size()
                  << " episodes unfinished (summary: complete false)\n";
      return 0;
    };
  });

  struct CompareOptions {
    std::string a, b, out;
  };
  auto co = std::make_shared<CompareOptions>();
  CLI::App* cmp = app.add_subcommand(
      "compare",
      "Two runs on the same episodes, paired by episode: differences and who fails where");
  cmp->add_option("a", co->a, "Run folder (or its episodes.jsonl): a")->required();
  cmp->add_option("b", co->b, "Run folder (or its episodes.jsonl): b")->required();
  cmp->add_option("--out", co->out, "Also write the comparison as JSON here");
  cmp->callback([co, &action] {
    action = [co] {
      if (!co->out.empty()) requireParentDir(co->out, "--out");
      const auto a = eval::readEpisodeResults(episodesFile(co->a));
      const auto b = eval::readEpisodeResults(episodesFile(co->b));
      const nlohmann::json c = eval::compareRuns(a, b, co->a, co->b);
      if (!co->out.empty()) core::writeFileAtomic(co->out, c.dump(2) + "\n");
      std::cout << eval::comparisonMarkdown(c);
      return 0;
    };
  });
}

}  // namespace sonar::apps
