#include "sonar/eval/runner.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <set>

#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/oracle_agent.hpp"
#include "sonar/policy/random_agent.hpp"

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

TEST(Runner, OracleSucceedsAndRandomDoesNot) {
  RunnerConfig c = config("oracle", 2);
  c.agent_name = "oracle";
  c.max_steps = 500;
  c.simulator.render = true;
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

TEST(Runner, EpisodeSeedsDependOnlyOnRunSeedAndId) {
  EXPECT_EQ(episodeSeed(3, "house_1001_7"), episodeSeed(3, "house_1001_7"));
  EXPECT_NE(episodeSeed(3, "house_1001_7"), episodeSeed(4, "house_1001_7"));
  EXPECT_NE(episodeSeed(3, "house_1001_7"), episodeSeed(3, "house_1001_8"));
}

}  // namespace
}  // namespace sonar::eval
