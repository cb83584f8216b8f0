#include "sonar/eval/runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>

#include "sim/test_worlds.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/episode_session.hpp"
#include "sonar/eval/oracle_agent.hpp"
#include "sonar/policy/random_agent.hpp"
#include "sonar/sim/scene_io.hpp"
#include "test_util.hpp"

namespace sonar::eval {
namespace {

namespace fs = std::filesystem;

const EpisodeDataset& tinyDataset() {
  static const EpisodeDataset kDataset = [] {
    SplitSpec spec;
    spec.name = "tiny";
    spec.house_seeds = {1003, 1004};
    spec.episodes_per_house = 5;
    spec.episode_stream = 99;
    const std::string dir = ::testing::TempDir() + "/tiny_split";
    EpisodeDataset ds = makeSplit(spec, dir, {});
    ds.base_dir = dir;
    return ds;
  }();
  return kDataset;
}

std::vector<std::string> sortedLines(const std::string& path) {
  std::ifstream in(path);
  std::vector<std::string> lines;
  std::string line;
  while (std::getline(in, line)) lines.push_back(line);
  std::sort(lines.begin(), lines.end());
  return lines;
}

RunnerConfig config(const std::string& name, int jobs) {
  RunnerConfig c;
  c.out_dir = ::testing::TempDir() + "/" + name;
  c.agent_name = "random";
  c.jobs = jobs;
  c.max_steps = 80;
  c.seed = 5;
  c.progress = false;
  c.simulator.render = false;  // the random agent needs no pixels; the oracle test renders
  return c;
}

const AgentFactory kRandom = [](const Privileged&) {
  return std::make_unique<policy::RandomAgent>();
};

TEST(Runner, ResultsDoNotDependOnJobs) {
  const auto one = runEvaluation(tinyDataset(), kRandom, config("jobs1", 1));
  const auto two = runEvaluation(tinyDataset(), kRandom, config("jobs2", 2));
  EXPECT_EQ(one.episodes_run, 10);
  EXPECT_EQ(sortedLines(config("jobs1", 1).out_dir + "/episodes.jsonl"),
            sortedLines(config("jobs2", 2).out_dir + "/episodes.jsonl"));
  EXPECT_EQ(one.summary.dump(), two.summary.dump());
}

TEST(Runner, ResumeGivesTheUninterruptedSummary) {
  const auto full = runEvaluation(tinyDataset(), kRandom, config("full", 1));
  // A run that stopped after 4 episodes, then a resumed run of all of them; the last line of
  // the first run is torn as if the process had been killed mid-write.
  RunnerConfig first = config("resumed", 2);
  first.max_episodes = 4;
  runEvaluation(tinyDataset(), kRandom, first);
  const std::string path = first.out_dir + "/episodes.jsonl";
  std::ofstream(path, std::ios::app) << "{\"episode_id\":\"house_10";
  RunnerConfig second = config("resumed", 2);
  second.resume = true;
  const auto resumed = runEvaluation(tinyDataset(), kRandom, second);
  EXPECT_EQ(resumed.episodes_run, 6);
  EXPECT_EQ(resumed.summary.dump(), full.summary.dump());
  EXPECT_EQ(sortedLines(path).size(), 10u);
}

TEST(Runner, ResumeRefusesAFolderFromAnotherRun) {
  RunnerConfig first = config("other_run", 1);
  first.max_episodes = 3;
  first.agent_config = {{"lock", {{"lock_confidence", 0.7}}}};
  runEvaluation(tinyDataset(), kRandom, first);
  const std::string results = first.out_dir + "/episodes.jsonl";
  const std::string run_json = first.out_dir + "/run.json";
  const auto before = sortedLines(results);
  ASSERT_EQ(before.size(), 3u);

  RunnerConfig other_seed = first;
  other_seed.resume = true;
  other_seed.max_episodes = 0;
  other_seed.seed = 6;
  EXPECT_EQ(test::errorOf([&] { runEvaluation(tinyDataset(), kRandom, other_seed); }),
            run_json +
                ": seed: the finished episodes here were run with other settings; use "
                "a new --out or run without --resume");
  RunnerConfig other_lock = first;
  other_lock.resume = true;
  other_lock.agent_config["lock"]["lock_confidence"] = 0.8;
  EXPECT_NE(test::errorOf([&] {
              runEvaluation(tinyDataset(), kRandom, other_lock);
            }).find(run_json + ": agent_config.lock.lock_confidence: "),
            std::string::npos);
  EXPECT_EQ(sortedLines(results), before);

  // The same run resumes; so does a folder from before run.json was written.
  RunnerConfig same = first;
  same.resume = true;
  same.max_episodes = 5;
  EXPECT_EQ(runEvaluation(tinyDataset(), kRandom, same).episodes_run, 2);
  fs::remove(run_json);
  same.max_episodes = 0;
  EXPECT_EQ(runEvaluation(tinyDataset(), kRandom, same).episodes_run, 5);
  EXPECT_TRUE(fs::exists(run_json));
}

/// The oracle's run: the whole step limit, and the frames it reads rendered.
RunnerConfig oracleConfig(const std::string& name) {
  RunnerConfig c = config(name, 2);
  c.agent_name = "oracle";
  c.max_steps = 500;
  c.simulator.render = true;
  return c;
}

TEST(Runner, OracleSucceedsAndRandomDoesNot) {
  const RunnerConfig c = oracleConfig("oracle");
  const auto oracle = runEvaluation(
      tinyDataset(), [](const Privileged& p) { return std::make_unique<OracleAgent>(p); }, c);
  EXPECT_GE(oracle.summary["success"].get<double>(), 0.9);
  EXPECT_GE(oracle.summary["spl"].get<double>(), 0.8);
  const auto random = runEvaluation(tinyDataset(), kRandom, config("random", 2));
  EXPECT_LE(random.summary["success"].get<double>(), 0.2);
  for (const char* key : {"agent", "disabled", "episodes", "success", "spl", "soft_spl", "dts",
                          "steps_mean", "per_category", "failure_reasons"}) {
    EXPECT_TRUE(oracle.summary.contains(key)) << key;
  }
}

/// The oracle logging two "locks": one as it sets out, one at its STOP (step as agents count
/// them: the actions taken before this one).
class LoggingOracle : public OracleAgent {
 public:
  using OracleAgent::OracleAgent;
  void reset(int goal_category, std::uint64_t seed) override {
    OracleAgent::reset(goal_category, seed);
    steps_ = 0;
    stop_step_ = -1;
  }
  core::Action act(const core::Observation& observation) override {
    const core::Action a = OracleAgent::act(observation);
    if (a == core::Action::kStop) stop_step_ = steps_;
    ++steps_;
    return a;
  }
  nlohmann::json episodeInfo() const override {
    const auto entry = [](int step, const char* outcome) {
      return nlohmann::json{{"step", step}, {"x_m", 0.0}, {"y_m", 0.0}, {"outcome", outcome}};
    };
    // Built by push_back: a braced list of one object is that object, not an array of it.
    nlohmann::json log = nlohmann::json::array();
    log.push_back(entry(0, "set out"));
    if (stop_step_ >= 0) log.push_back(entry(stop_step_, "stop: oracle"));
    nlohmann::json info = nlohmann::json::object();
    info["lock_log"] = std::move(log);
    return info;
  }

 private:
  int steps_ = 0, stop_step_ = -1;
};

TEST(Runner, LockAnatomyCountsTheLocksLoggedWhereAStopWouldSucceed) {
  const RunnerConfig c = oracleConfig("logging_oracle");
  const auto run = runEvaluation(
      tinyDataset(), [](const Privileged& p) { return std::make_unique<LoggingOracle>(p); }, c);
  const nlohmann::json& a = run.summary["lock_anatomy"];
  const int episodes = run.summary["episodes"].get<int>();
  const int successes =
      static_cast<int>(std::lround(run.summary["success"].get<double>() * episodes));
  ASSERT_GE(successes, 1);
  EXPECT_EQ(a["stop: oracle"]["from_view_point"].get<int>(), successes) << a.dump();
  EXPECT_EQ(a["set out"]["from_view_point"].get<int>(), 0) << a.dump();  // starts are ≥ 1 m off
  EXPECT_EQ(a["set out"]["at_goal"].get<int>() + a["set out"]["elsewhere"].get<int>(), episodes);
}

// The two-floor house with a bed upstairs and a sofa downstairs: episodes across floors are
// made, written and read with their floors, and the oracle walks the stairs to solve them.
TEST(Runner, CrossFloorEpisodesAreMadeSavedAndSolvedByTheOracle) {
  sim::Scene house = sim::test::twoFloorHouse();
  house.objects.push_back(
      sim::test::boxObject(2, "bed", {1.2, 3.0, 3.3}, {1.6, 1.0, 0.6}, 0.0, /*room=*/1));
  house.objects.push_back(
      sim::test::boxObject(3, "sofa", {6.6, 3.3, 0.4}, {1.6, 0.8, 0.8}, 0.0, /*room=*/0));
  const std::string dir = ::testing::TempDir() + "/floor_episodes";
  fs::create_directories(dir + "/scenes");
  sim::saveScene(house, dir + "/scenes/two_floors.json");
  EpisodeDataset made;
  makeSceneEpisodes(house, "scenes/two_floors.json", 12, 11, {}, made);
  ASSERT_EQ(made.episodes.size(), 12u);
  int cross = 0;
  for (const auto& e : made.episodes) {
    ASSERT_TRUE(e.floors.has_value()) << e.episode_id;
    EXPECT_EQ(e.start_height_m, house.elevation(e.floors->start_floor)) << e.episode_id;
    const bool bed = e.object_category == "bed";
    EXPECT_EQ(e.floors->goal_floor, bed ? 1 : 0) << e.episode_id;
    // Each category is on one floor only: a goal on another floor is the only goal.
    ASSERT_TRUE(e.floors->goal_on_start_floor.has_value()) << e.episode_id;
    EXPECT_EQ(*e.floors->goal_on_start_floor, e.floors->sameFloor()) << e.episode_id;
    if (!e.floors->sameFloor()) {
      ++cross;
      EXPECT_GT(e.geodesic_distance_m, 5.0) << e.episode_id;  // up or down the 5 m flight
    }
  }
  EXPECT_GT(cross, 0);
  for (const auto& g : made.goals_by_category.at(goalsKey("scenes/two_floors.json", "bed")))
    EXPECT_EQ(g.floor_height_m, 3.0);
  saveDataset(made, dir + "/floors.json.gz");
  const EpisodeDataset ds = loadDataset(dir + "/floors.json.gz");
  for (std::size_t i = 0; i < ds.episodes.size(); ++i) {
    EXPECT_EQ(ds.episodes[i].start_height_m, made.episodes[i].start_height_m);
    EXPECT_EQ(ds.episodes[i].floors->start_floor, made.episodes[i].floors->start_floor);
    EXPECT_EQ(ds.episodes[i].floors->goal_floor, made.episodes[i].floors->goal_floor);
    EXPECT_EQ(ds.episodes[i].floors->goal_on_start_floor,
              made.episodes[i].floors->goal_on_start_floor);
  }
  RunnerConfig c = config("floor_oracle", 2);
  c.agent_name = "oracle";
  c.max_steps = 500;
  const auto oracle = runEvaluation(
      ds, [](const Privileged& p) { return std::make_unique<OracleAgent>(p); }, c);
  EXPECT_EQ(oracle.summary["by_floor"]["cross_floor"]["episodes"].get<int>(), cross);
  EXPECT_EQ(oracle.summary["by_floor"]["cross_floor"]["success"].get<double>(), 1.0);
  EXPECT_EQ(oracle.summary["by_floor"]["same_floor"]["success"].get<double>(), 1.0);
  EXPECT_EQ(oracle.summary["by_floor"]["other_floor_only"]["episodes"].get<int>(), cross);
}

TEST(Runner, ResumeNamesABadLineOfEpisodesJsonl) {
  RunnerConfig c = config("resume_bad_line", 1);
  c.max_episodes = 1;
  fs::remove_all(c.out_dir);
  fs::create_directories(c.out_dir);
  const std::string path = c.out_dir + "/episodes.jsonl";
  {
    std::ofstream out(path);
    out << R"({"episode_id": "house_1003_0"})"
        << "\n";
  }
  c.resume = true;
  EXPECT_EQ(test::errorOf([&] { runEvaluation(tinyDataset(), kRandom, c); }),
            path +
                ": line 1: not an episode result (key 'scene_id' not found); remove the file "
                "or run without --resume");
  EXPECT_EQ(test::fileText(path), "{\"episode_id\": \"house_1003_0\"}\n");  // left as it was
}

/// Turns left on the spot every step: it ends where it started, 30° further round per step.
class SpinningAgent : public policy::Agent {
 public:
  void reset(int, std::uint64_t) override {}
  core::Action act(const core::Observation&) override { return core::Action::kTurnLeft; }
  std::string name() const override { return "spin"; }
};

/// Spins and records whether each observation carried an RGB image.
class RgbProbe : public SpinningAgent {
 public:
  RgbProbe(bool uses_rgb, std::vector<bool>* seen) : uses_rgb_(uses_rgb), seen_(seen) {}
  core::Action act(const core::Observation& obs) override {
    seen_->push_back(!obs.rgb.empty());
    return SpinningAgent::act(obs);
  }
  bool usesRgb() const override { return uses_rgb_; }

 private:
  bool uses_rgb_;
  std::vector<bool>* seen_;
};

TEST(Runner, RgbIsRenderedOnlyForAnAgentOrObserverThatReadsIt) {
  for (const bool uses : {true, false}) {
    RunnerConfig c = config(uses ? "rgb_used" : "rgb_unused", 1);
    c.max_steps = 3;
    c.max_episodes = 1;
    c.simulator.render = true;
    std::vector<bool> seen;
    runEvaluation(
        tinyDataset(), [&](const Privileged&) { return std::make_unique<RgbProbe>(uses, &seen); },
        c);
    ASSERT_EQ(seen.size(), 3u);
    for (const bool had_rgb : seen) EXPECT_EQ(had_rgb, uses);
  }
}

TEST(Runner, RecordsWhereTheAgentEndedAndWhetherItSawTheTarget) {
  RunnerConfig c = config("end_pose", 1);
  c.max_steps = 5;
  c.max_episodes = 3;
  c.simulator.render = true;  // the last frame decides target_in_view_at_end
  runEvaluation(
      tinyDataset(), [](const Privileged&) { return std::make_unique<SpinningAgent>(); }, c);
  std::ifstream in(c.out_dir + "/episodes.jsonl");
  std::map<std::string, EpisodeResult> ended;
  for (std::string line; std::getline(in, line);) {
    const EpisodeResult r = resultFromJson(nlohmann::json::parse(line));
    ended[r.episode_id] = r;
  }
  ASSERT_EQ(ended.size(), 3u);
  for (int i = 0; i < 3; ++i) {
    const Episode& ep = tinyDataset().episodes[i];
    const EpisodeResult& r = ended.at(ep.episode_id);
    EXPECT_NEAR(r.end_x_m, ep.start_position.x(), 1e-9);
    EXPECT_NEAR(r.end_y_m, ep.start_position.y(), 1e-9);
    const double turned =
        core::radToDeg(core::wrapAngle(core::degToRad(r.end_yaw_deg) - ep.start_yaw_rad));
    EXPECT_NEAR(turned, 150.0, 1e-6) << ep.episode_id;
    // Seen at the end implies seen at some point.
    if (r.target_in_view_at_end) {
      EXPECT_TRUE(r.target_seen) << ep.episode_id;
    }
  }
}

TEST(LockAnatomy, LogsAreCheckedAgainstTheGoalObjectsOnTheLocksFloor) {
  sim::Scene house = sim::test::emptyScene("anatomy");
  house.floors = {{0.0}, {3.0}};
  house.objects.push_back(sim::test::boxObject(1, "bed", {3.0, 0.0, 0.25}, {2.0, 1.4, 0.5}));
  house.objects.push_back(sim::test::boxObject(2, "chair", {6.0, 0.0, 0.4}, {0.5, 0.5, 0.8}));
  house.objects.push_back(sim::test::boxObject(3, "bed", {10.0, 0.0, 3.25}, {2.0, 1.4, 0.5}));
  Episode ep;
  ep.object_category = "bed";
  ep.start_position = {1.0, 0.0};
  ep.start_yaw_rad = M_PI / 2;  // map (x, y) is world (1 - y, x)
  const auto entry = [](double x, double y, double floor_m, const char* outcome) {
    return nlohmann::json{
        {"x_m", x}, {"y_m", y}, {"floor_height_m", floor_m}, {"outcome", outcome}};
  };
  const nlohmann::json log = {
      entry(1.2, -2.0, 0.0, "stop: target_reached"),      // world (3, 1.2): 0.5 m off the bed
      entry(0.0, -5.0, 0.0, "not seen when approached"),  // the chair
      entry(0.0, -9.0, 0.0, "not seen when approached"),  // under the upstairs bed
      entry(0.0, -9.0, 3.0, "the VLM does not see it"),   // at the upstairs bed
      {{"x_m", "one"}, {"y_m", 0.0}, {"outcome", "x"}},   // not a lock entry: skipped
  };
  const nlohmann::json a = lockAnatomy(log, house, ep);
  EXPECT_EQ(a["stop: target_reached"]["at_goal"], 1);
  EXPECT_EQ(a["stop: target_reached"]["elsewhere"], 0);
  EXPECT_EQ(a["not seen when approached"]["at_goal"], 0);
  EXPECT_EQ(a["not seen when approached"]["elsewhere"], 2);
  EXPECT_EQ(a["the VLM does not see it"]["at_goal"], 1);
  EXPECT_EQ(a.size(), 3u);
  EXPECT_TRUE(lockAnatomy(nlohmann::json::object(), house, ep).empty());
  EXPECT_FALSE(a["stop: target_reached"].contains("from_view_point"));

  // With where the agent stood: the entries logged at a step spent at a view point.
  nlohmann::json stepped = log;
  for (int i = 0; i < 4; ++i) stepped[i]["step"] = 10 * i;  // steps 0, 10, 20, 30
  const nlohmann::json b =
      lockAnatomy(stepped, house, ep, [](int step) { return step == 0 || step == 30; });
  EXPECT_EQ(b["stop: target_reached"]["from_view_point"], 1);
  EXPECT_EQ(b["not seen when approached"]["from_view_point"], 0);
  EXPECT_EQ(b["the VLM does not see it"]["from_view_point"], 1);
  EXPECT_EQ(b["not seen when approached"]["elsewhere"], 2);

  // Kept in the result line and summed in the summary.
  EpisodeResult r;
  r.episode_id = "e";
  r.scene_id = "s";
  r.object_category = "bed";
  r.failure_reason = "success";
  r.lock_anatomy = a;
  EXPECT_EQ(resultFromJson(resultToJson(r)).lock_anatomy, a);
  EpisodeResult r2 = r;
  r2.episode_id = "f";
  const nlohmann::json s = summarize({r, r2}, "sonar", {});
  EXPECT_EQ(s["lock_anatomy"]["not seen when approached"]["elsewhere"], 4);
  EXPECT_EQ(s["lock_anatomy"]["the VLM does not see it"]["at_goal"], 2);
}

TEST(Runner, EpisodeSeedsDependOnlyOnRunSeedAndId) {
  EXPECT_EQ(episodeSeed(3, "house_1001_7"), episodeSeed(3, "house_1001_7"));
  EXPECT_NE(episodeSeed(3, "house_1001_7"), episodeSeed(4, "house_1001_7"));
  EXPECT_NE(episodeSeed(3, "house_1001_7"), episodeSeed(3, "house_1001_8"));
}

}  // namespace
}  // namespace sonar::eval
