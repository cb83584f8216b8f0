// `sonar ablate` (the paper's Table 2 on our benchmark) and `sonar bench step`.

#include <chrono>
#include <cmath>
#include <csignal>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <iostream>
#include <map>
#include <memory>
#include <set>
#include <sstream>

#include <unistd.h>

#include "apps/sonar/agent_factory.hpp"
#include "apps/sonar/benches.hpp"
#include "apps/sonar/commands.hpp"
#include "apps/sonar/distributed.hpp"
#include "apps/sonar/episode_recorder.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/core/statistics.hpp"
#include "sonar/eval/comparison.hpp"
#include "sonar/eval/dataset.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/metrics.hpp"
#include "sonar/eval/runner.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "sonar/sim/scene_io.hpp"
#include "sonar/sim/simulator.hpp"

namespace sonar::apps {

namespace fs = std::filesystem;

perception::RelatednessTable defaultRelatedness();  // perceive_commands.cpp

namespace {

extern "C" void onAblateInterrupt(int) { eval::requestStop(); }

/// One row of the ablation table.
struct AblationRow {
  std::string name;
  std::string agent;
  std::vector<std::string> disabled;
  double paper_sr = -1.0, paper_spl = -1.0;  ///< Table 2 of the paper (MP3D), where it has one.
};

/// Table 2's nine rows in the paper's order (named by the components kept), then baselines.
std::vector<AblationRow> ablationRows() {
  return {
      {"STL+TPM", "sonar", {"MOL", "VM"}, 33.1, 14.8},
      {"STL+VM", "sonar", {"MOL", "TPM"}, 32.1, 13.4},
      {"STL+TPM+VM", "sonar", {"MOL"}, 35.5, 16.5},
      {"MOL+TPM", "sonar", {"STL", "VM"}, 34.7, 15.3},
      {"MOL+VM", "sonar", {"STL", "TPM"}, 33.5, 14.2},
      {"MOL+TPM+VM", "sonar", {"STL"}, 36.6, 16.8},
      {"STL+MOL+TPM", "sonar", {"VM"}, 36.2, 16.4},
      {"STL+MOL+VM", "sonar", {"TPM"}, 35.6, 15.3},
      {"full", "sonar", {}, 38.4, 17.7},
      {"frontier", "frontier", {}},
      {"fbe", "fbe", {}},
      {"random", "random", {}},
      {"oracle", "oracle", {}},
  };
}

using eval::intervalText;
using eval::percentText;

std::string tableMarkdown(const nlohmann::json& table) {
  std::ostringstream md;
  md << "# Ablation (paper Table 2) and baselines\n\n"
     << "Dataset `" << table["dataset"].get<std::string>() << "`, " << table["episodes"].get<int>()
     << " episodes per row, detector `" << table["detector"].get<std::string>()
     << "`. Rates in %; 95 % intervals: Wilson for SR, normal for SPL; "
        "Δ columns are paired differences to `full` over the same episodes.\n\n"
     << "| row | STL | MOL | TPM | VM | SR | SR 95 % | SPL | SPL 95 % | SoftSPL | DTS [m] "
        "| ΔSR vs full [95 %] | ΔSPL vs full [95 %] | paper SR | paper SPL |\n"
     << "|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n";
  for (const auto& r : table["rows"]) {
    const bool sonar = r["agent"] == "sonar";
    std::set<std::string> off;
    for (const auto& d : r["disabled"]) off.insert(d.get<std::string>());
    auto mark = [&](const char* c) { return sonar ? (off.count(c) ? "" : "✓") : "–"; };
    auto delta = [&](const char* key) -> std::string {
      if (!r.contains(key) || r[key].is_null()) return "";
      return percentText(r[key]["mean"].get<double>()) + " " + intervalText(r[key]["ci"]);
    };
    auto paper = [&](const char* key) -> std::string {
      if (!r.contains(key)) return "";
      std::ostringstream ss;
      ss << std::fixed << std::setprecision(1) << r[key].get<double>();
      return ss.str();
    };
    std::ostringstream dts;
    dts << std::fixed << std::setprecision(2) << r["dts"].get<double>();
    md << "| " << r["name"].get<std::string>() << " | " << mark("STL") << " | " << mark("MOL")
       << " | " << mark("TPM") << " | " << mark("VM") << " | "
       << percentText(r["success"].get<double>()) << " | " << intervalText(r["success_ci"]) << " | "
       << percentText(r["spl"].get<double>()) << " | " << intervalText(r["spl_ci"]) << " | "
       << percentText(r["soft_spl"].get<double>()) << " | " << dts.str() << " | "
       << delta("delta_success_vs_full") << " | " << delta("delta_spl_vs_full") << " | "
       << paper("paper_success") << " | " << paper("paper_spl") << " |\n";
  }
  md << "\nFailure reasons per row:\n\n| row | reasons |\n|---|---|\n";
  for (const auto& r : table["rows"]) {
    md << "| " << r["name"].get<std::string>() << " | ";
    bool first = true;
    for (const auto& [k, v] : r["failure_reasons"].items()) {
      if (k == "success") continue;
      md << (first ? "" : ", ") << k << " " << v.get<int>();
      first = false;
    }
    md << " |\n";
  }
  md << "\nFailure anatomy per row (shares of all episodes, %; docs/evaluation.md):\n\n"
     << "| row | timeout | false-positive STOP | STOP short of the goal | stuck |\n"
     << "|---|---|---|---|---|\n";
  for (const auto& r : table["rows"]) {
    const nlohmann::json a = r.value("failure_anatomy", nlohmann::json::object());
    auto share = [&](const char* k) { return percentText(a.value(k, 0.0)); };
    md << "| " << r["name"].get<std::string>() << " | " << share("timeout") << " | "
       << share("false_positive_stop") << " | " << share("stop_short_of_goal") << " | "
       << share("stuck") << " |\n";
  }
  return md.str();
}

/// Per-episode success and SPL of a row's episodes.jsonl, restricted to the run's episodes
/// (a row folder may hold more from an earlier, longer run); null `selected`: every line.
std::map<std::string, std::map<std::string, double>> perEpisode(
    const std::string& path, const std::set<std::string>* selected) {
  std::map<std::string, std::map<std::string, double>> out;  // metric -> episode -> value
  std::ifstream in(path);
  std::string line;
  for (int number = 1; std::getline(in, line); ++number) {
    if (line.empty()) continue;
    const auto r = eval::resultFromLine(line, path, number);
    if (selected && !selected->count(r.episode_id)) continue;
    out["success"][r.episode_id] = r.scores.success ? 1.0 : 0.0;
    out["spl"][r.episode_id] = r.scores.spl;
  }
  return out;
}

/// A row of table.json: the row's summary with its name and the paper's numbers.
nlohmann::json tableRow(nlohmann::json summary, const AblationRow& r) {
  summary["name"] = r.name;
  if (r.paper_sr >= 0) {
    summary["paper_success"] = r.paper_sr;
    summary["paper_spl"] = r.paper_spl;
  }
  summary.erase("per_category");
  summary.erase("agent_config");
  return summary;
}

using RowEpisodes = std::map<std::string, std::map<std::string, std::map<std::string, double>>>;

/// Adds each row's paired differences to `full`, writes table.json and table.md into `out`
/// and returns the Markdown.
std::string finishTable(nlohmann::json& table, RowEpisodes& results, const std::string& out) {
  int episodes = 0;
  for (auto& row : table["rows"]) {
    episodes = row["episodes"].get<int>();
    if (!results.count("full")) continue;
    const auto& mine = results[row["name"].get<std::string>()];
    row["delta_success_vs_full"] =
        eval::pairedDifference(mine.at("success"), results["full"].at("success"));
    row["delta_spl_vs_full"] = eval::pairedDifference(mine.at("spl"), results["full"].at("spl"));
  }
  table["episodes"] = episodes;
  core::writeFileAtomic((fs::path(out) / "table.json").string(), table.dump(2) + "\n");
  const std::string md = tableMarkdown(table);
  core::writeFileAtomic((fs::path(out) / "table.md").string(), md);
  return md;
}

AblationRow ablationRow(const std::string& name, const std::string& where) {
  for (const AblationRow& r : ablationRows()) {
    if (r.name == name) return r;
  }
  throw core::InputError(where, "rows", "unknown row '" + name + "'");
}

}  // namespace

int mergeAblation(const eval::MergeOptions& options) {
  // The rows of the first shard's table, which every shard must have.
  std::vector<std::string> names;
  nlohmann::json first;
  for (const auto& dir : options.run_dirs) {
    const std::string path = (fs::path(dir) / "table.json").string();
    if (!fs::exists(path)) throw core::InputError(path, "", "not an ablate folder (no table.json)");
    const nlohmann::json t = core::readJsonFile(path);
    std::vector<std::string> mine;
    try {
      for (const auto& r : t.at("rows")) mine.push_back(r.at("name").get<std::string>());
    } catch (const nlohmann::json::exception&) {
      throw core::InputError(path, "rows", "expected rows with names");
    }
    if (names.empty()) {
      names = mine;
      first = t;
    } else if (mine != names) {
      throw core::InputError(path, "rows", "other rows than " + options.run_dirs.front() + "'s");
    }
  }
  auto rowOptions = [&](const std::string& name, bool check_only) {
    eval::MergeOptions m = options;
    m.run_dirs.clear();
    for (const auto& dir : options.run_dirs) m.run_dirs.push_back((fs::path(dir) / name).string());
    m.out_dir = (fs::path(options.out_dir) / name).string();
    m.check_only = check_only;
    return m;
  };
  // Every row is checked before any is written.
  for (const auto& name : names) eval::mergeShards(rowOptions(name, true));
  nlohmann::json table;
  table["dataset"] = first.value("dataset", "");
  table["detector"] = first.value("detector", "default");
  table["seed"] = first.value("seed", nlohmann::json(0));
  table["rows"] = nlohmann::json::array();
  RowEpisodes results;
  for (const auto& name : names) {
    const eval::MergeOptions row = rowOptions(name, false);
    const eval::MergeReport report = eval::mergeShards(row);
    table["rows"].push_back(tableRow(report.summary, ablationRow(name, options.run_dirs.front())));
    results[name] = perEpisode(row.out_dir + "/episodes.jsonl", nullptr);  // exactly the run's
  }
  std::cout << finishTable(table, results, options.out_dir);
  return 0;
}

void addAgentCommands(CLI::App& app, Action& action) {
  struct AblateOptions {
    std::string dataset, out, rows;
    AgentOptions agent_flags;
    RunFlags run;
  };
  auto o = std::make_shared<AblateOptions>();
  CLI::App* ab = app.add_subcommand(
      "ablate", "The paper's nine ablation rows and the baselines on the same episodes");
  ab->add_option("--dataset", o->dataset, "Episodes (.json.gz)")->required();
  addRunFlags(*ab, o->run);
  ab->add_option("--rows", o->rows, "Comma list of rows to run (default: all)");
  addAgentFlags(*ab, o->agent_flags);
  ab->add_option("--out", o->out, "Output folder: one folder per row, table.json, table.md")
      ->required();
  ab->callback([o, &action] {
    action = [o] {
      eval::RunnerConfig run_config;
      applyRunFlags(o->run, run_config);  // checks the flags before anything runs
      std::vector<AblationRow> rows;
      std::set<std::string> wanted;
      std::stringstream ss(o->rows);
      for (std::string item; std::getline(ss, item, ',');) {
        if (!item.empty()) wanted.insert(item);
      }
      for (const auto& r : ablationRows()) {
        if (wanted.empty() || wanted.count(r.name)) rows.push_back(r);
      }
      for (const auto& w : wanted) {
        bool known = false;
        for (const auto& r : ablationRows()) known = known || r.name == w;
        if (!known) throw core::InputError("--rows", "", "unknown row '" + w + "'");
      }
      // Check every row's agent before running any.
      std::vector<eval::AgentFactory> factories;
      std::vector<nlohmann::json> configs;
      AgentOptions flags = o->agent_flags;
      makeAgent(flags);  // bad flags fail before the dataset is read
      const eval::EpisodeDataset ds = eval::loadDataset(o->dataset);
      applyDatasetDefaults(ds.info, flags);
      for (const auto& r : rows) {
        AgentOptions a = flags;
        a.agent = r.agent;
        a.disabled = r.disabled;
        AgentSetup setup = makeAgent(a);
        factories.push_back(std::move(setup.factory));
        configs.push_back(std::move(setup.run_config));
      }
      // The episodes every row runs: the first --episodes of the dataset, of this --shard.
      std::set<std::string> selected;
      for (std::size_t i = 0; i < ds.episodes.size(); ++i) {
        if (o->run.episodes > 0 && static_cast<int>(i) >= o->run.episodes) break;
        if (eval::inShard(ds.episodes[i].episode_id, run_config.shard))
          selected.insert(ds.episodes[i].episode_id);
      }
      std::signal(SIGINT, onAblateInterrupt);
      std::signal(SIGTERM, onAblateInterrupt);
      fs::create_directories(o->out);
      nlohmann::json table;
      table["dataset"] = o->dataset;
      table["detector"] = flags.detector.empty() ? "default" : flags.detector;
      table["seed"] = o->run.seed;
      table["rows"] = nlohmann::json::array();
      RowEpisodes results;
      for (std::size_t i = 0; i < rows.size(); ++i) {
        const AblationRow& r = rows[i];
        eval::RunnerConfig config;
        config.out_dir = (fs::path(o->out) / r.name).string();
        config.agent_name = r.agent;
        config.disabled = r.disabled;
        applyRunFlags(o->run, config);
        config.agent_config = configs[i];
        std::cerr << "ablate: row " << (i + 1) << "/" << rows.size() << " " << r.name << "\n";
        const auto run = runDistributed(ds, factories[i], config, o->run.mpi, o->run.mpi_block);
        if (!run) continue;  // an MPI rank other than 0 helps with every row, writes nothing
        const eval::RunOutcome& outcome = *run;
        if (outcome.interrupted) {
          std::cerr << "interrupted: finished episodes are kept; rerun with --resume\n";
          return 130;
        }
        table["rows"].push_back(tableRow(outcome.summary, r));
        results[r.name] = perEpisode(config.out_dir + "/episodes.jsonl", &selected);
      }
      if (table["rows"].empty() && !rows.empty()) return 0;  // not rank 0
      std::cout << finishTable(table, results, o->out);
      return 0;
    };
  });
}

void addStepBench(CLI::App& bench, Action& action) {
  struct Options {
    StepBenchOptions bench;
    std::string out;
  };
  auto o = std::make_shared<Options>();
  CLI::App* st = bench.add_subcommand(
      "step", "Time one SONAR agent step (perception, mapping, TPM, DAR, planning) on one core");
  st->add_option("--dataset", o->bench.dataset,
                 "Episodes (.json.gz); default: 3 episodes in each of train houses 1-2");
  st->add_option("--profile", o->bench.profile,
                 "House profile of the default episodes: default or mp3d (seeds 1-2)");
  st->add_option("--episodes", o->bench.episodes, "Episodes to run");
  st->add_option("--max-steps", o->bench.max_steps, "Step limit per episode");
  addAgentFlags(*st, o->bench.agent_flags);
  st->add_option("--out", o->out, "Also write the JSON here");
  st->callback([o, &action] {
    action = [o] {
      emitJson(stepBench(o->bench), o->out);
      return 0;
    };
  });
}

nlohmann::json stepBench(const StepBenchOptions& o) {
  if (o.episodes <= 0 || o.max_steps <= 0)
    throw core::InputError("--episodes/--max-steps", "", "expected positive values");
  eval::EpisodeDataset ds;
  fs::path temp;
  if (o.dataset.empty()) {
    temp = fs::temp_directory_path() / ("sonar_bench_step_" + std::to_string(::getpid()));
    eval::SplitSpec spec;
    spec.name = "bench";
    spec.house_seeds = {1, 2};
    spec.episodes_per_house = 3;
    spec.episode_stream = 7;
    spec.profile = o.profile;
    if (o.profile != "default") spec.detector = "realistic";  // as on the hard splits
    ds = eval::makeSplit(spec, temp.string(), {});
    ds.base_dir = temp.string();
  } else {
    ds = eval::loadDataset(o.dataset);
  }
  AgentOptions flags = o.agent_flags;
  applyDatasetDefaults(ds.info, flags);
  // One core: one renderer thread (timed apart), one libtorch thread.
  const eval::AgentFactory factory = makeAgent(flags).factory;
  sim::SimulatorConfig sim_config;
  sim_config.renderer.threads = 1;
  sim::Simulator sim(sim_config);
  eval::Privileged privileged;
  privileged.simulator = &sim;
  auto agent_base = factory(privileged);
  auto* agent = dynamic_cast<policy::SonarAgent*>(agent_base.get());
  std::map<std::string, std::vector<double>> ms;
  std::map<std::string, std::shared_ptr<const sim::Scene>> scenes;
  using Clock = std::chrono::steady_clock;
  const int n = std::min<int>(o.episodes, static_cast<int>(ds.episodes.size()));
  int steps = 0;
  for (int e = 0; e < n; ++e) {
    const eval::Episode& ep = ds.episodes[e];
    auto& scene = scenes[ep.scene_id];
    if (!scene) {
      scene = std::make_shared<const sim::Scene>(
          sim::loadScene((fs::path(ds.base_dir) / ep.scene_id).string()));
    }
    core::Pose2 start;
    start.position_m = ep.start_position;
    start.yaw_rad = ep.start_yaw_rad;
    const int goal = *core::labelId(ep.object_category);
    const core::Observation* obs = &sim.reset(scene, start, goal);
    agent->reset(goal, eval::episodeSeed(0, ep.episode_id));
    for (int s = 0; s < o.max_steps; ++s) {
      auto t0 = Clock::now();
      const core::Action a = agent->act(*obs);
      ms["step"].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
      const auto& tr = agent->lastStep();
      ms["perception"].push_back(tr.perception_ms);
      ms["mapping"].push_back(tr.mapping_ms);
      ms["tpm"].push_back(tr.tpm_ms);
      ms["dar"].push_back(tr.dar_ms);
      ms["planning"].push_back(tr.planning_ms);
      ++steps;
      if (a == core::Action::kStop) break;
      t0 = Clock::now();
      obs = &sim.step(a);
      ms["render"].push_back(std::chrono::duration<double, std::milli>(Clock::now() - t0).count());
    }
  }
  if (!temp.empty()) fs::remove_all(temp);
  nlohmann::json j;
  j["episodes"] = n;
  j["steps"] = steps;
  j["width"] = 640;
  j["height"] = 480;
  j["threads"] = 1;
  j["step_ms_median"] = core::quantile(ms["step"], 0.5);
  j["step_ms_p90"] = core::quantile(ms["step"], 0.9);
  j["render_ms_median"] = core::quantile(ms["render"], 0.5);
  j["render_ms_p90"] = core::quantile(ms["render"], 0.9);
  nlohmann::json parts;
  for (const char* k : {"perception", "mapping", "tpm", "dar", "planning"}) {
    double sum = 0.0;
    for (double v : ms[k]) sum += v;
    parts[k] = {{"median_ms", core::quantile(ms[k], 0.5)},
                {"p90_ms", core::quantile(ms[k], 0.9)},
                {"mean_ms", ms[k].empty() ? 0.0 : sum / ms[k].size()}};
  }
  j["parts"] = parts;
  return j;
}

void addDemoCommand(CLI::App& app, Action& action) {
  struct DemoOptions {
    std::string out = "demo";
    int episodes = 3, jobs = 2;
  };
  auto o = std::make_shared<DemoOptions>();
  CLI::App* demo = app.add_subcommand(
      "demo", "Run the full SONAR agent on a few val episodes: videos, panels, summary.html");
  demo->add_option("--out", o->out, "Output folder (default demo/)");
  demo->add_option("--episodes", o->episodes, "Episodes to run (default 3)");
  demo->add_option("--jobs", o->jobs, "Worker threads (default 2)");
  demo->callback([o, &action] {
    action = [o] {
      if (o->episodes <= 0 || o->episodes > 200)
        throw core::InputError("--episodes", "", "expected 1..200");
      if (o->jobs <= 0) throw core::InputError("--jobs", "", "expected a positive integer");
      const auto t0 = std::chrono::steady_clock::now();
      fs::create_directories(o->out);
      // The first val house and its first episodes (the same as val_mini's); reused if there.
      eval::SplitSpec spec = eval::splitSpec("val");
      spec.name = "demo";
      spec.house_seeds.resize(1);
      spec.keep_first = o->episodes;
      const std::string dataset_path = (fs::path(o->out) / "demo.json.gz").string();
      eval::EpisodeDataset ds;
      bool reused = false;
      if (fs::exists(dataset_path)) {
        try {
          ds = eval::loadDataset(dataset_path);
          reused = static_cast<int>(ds.episodes.size()) == o->episodes;
        } catch (const core::InputError&) {
          reused = false;  // unreadable: make it again
        }
      }
      if (!reused) {
        std::cerr << "demo: generating house " << spec.house_seeds[0] << " and " << o->episodes
                  << " episodes\n";
        ds = eval::makeSplit(spec, o->out, {});
        eval::saveDataset(ds, dataset_path);
        ds = eval::loadDataset(dataset_path);
      }
      const AgentSetup agent = makeAgent(AgentOptions{});
      eval::RunnerConfig config;
      config.agent_config = agent.run_config;
      config.out_dir = (fs::path(o->out) / "run").string();
      config.agent_name = "sonar";
      config.jobs = o->jobs;
      RecorderOptions recorder;
      recorder.mode = VideoMode::kAll;
      recorder.out_dir = config.out_dir;
      recorder.key_panels = true;
      const auto stats = std::make_shared<RecorderStats>();
      config.observer = makeRecorder(recorder, stats);
      std::signal(SIGINT, onAblateInterrupt);
      std::signal(SIGTERM, onAblateInterrupt);
      const auto outcome = eval::runEvaluation(ds, agent.factory, config);
      if (outcome.interrupted) return 130;
      const auto& s = outcome.summary;
      const double seconds =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
      std::ostringstream msg;
      msg << std::fixed << std::setprecision(3) << "demo: " << s["episodes"].get<int>()
          << " episodes of the full SONAR agent in " << ds.episodes.front().scene_id << ", SR "
          << s["success"].get<double>() << ", SPL " << s["spl"].get<double>() << " ("
          << std::setprecision(0) << seconds << " s)\n";
      std::cout << msg.str();
      const std::string first = ds.episodes.front().episode_id;
      const fs::path run = config.out_dir;
      std::cout << "video:      " << (run / "videos" / (first + ".mp4")).string() << "\n"
                << "trajectory: " << (run / "trajectories" / (first + ".png")).string() << "\n"
                << "panels:     " << (run / "panels").string() << "/\n"
                << "summary:    " << (run / "summary.html").string() << "\n";
      return 0;
    };
  });
}

}  // namespace sonar::apps
