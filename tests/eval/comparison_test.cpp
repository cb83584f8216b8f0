#include "sonar/eval/comparison.hpp"

#include <cmath>
#include <filesystem>
#include <fstream>

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace sonar::eval {
namespace {

namespace fs = std::filesystem;

EpisodeResult episode(const std::string& id, const std::string& scene, bool success, double spl,
                      double start_m, const std::string& reason = "") {
  EpisodeResult r;
  r.episode_id = id;
  r.scene_id = scene;
  r.object_category = "chair";
  r.scores.success = success;
  r.scores.spl = success ? spl : 0.0;
  r.geodesic_start_m = start_m;
  r.stop_called = success || reason == "stopped_too_far";
  r.failure_reason = success ? "success" : reason;
  return r;
}

// Six shared episodes in two scenes: a solves 0-3, b solves 0, 1, 4; both fail 5.
struct TwoRuns {
  std::vector<EpisodeResult> a{
      episode("e0", "s1", true, 0.8, 2.0),
      episode("e1", "s1", true, 0.6, 5.0),
      episode("e2", "s1", true, 0.5, 9.0),
      episode("e3", "s2", true, 0.4, 13.0),
      episode("e4", "s2", false, 0.0, 3.0, "timeout_target_seen"),
      episode("e5", "s2", false, 0.0, 6.0, "stopped_too_far"),
      episode("only_a", "s2", true, 1.0, 1.0),
  };
  std::vector<EpisodeResult> b{
      episode("e5", "s2", false, 0.0, 6.0, "stopped_too_far"),
      episode("e4", "s2", true, 0.7, 3.0),
      episode("e3", "s2", false, 0.0, 13.0, "timeout_target_never_seen"),
      episode("e2", "s1", false, 0.0, 9.0, "stopped_too_far"),
      episode("e1", "s1", true, 0.3, 5.0),
      episode("e0", "s1", true, 0.8, 2.0),
  };
};

TEST(Comparison, PairsEpisodesByIdAndCountsWhoSolvesWhat) {
  const TwoRuns runs;
  const auto c = compareRuns(runs.a, runs.b, "A", "B");
  EXPECT_EQ(c["episodes"], 6);
  EXPECT_EQ(c["only_in_a"], 1);  // "only_a" is left out of every number below
  EXPECT_EQ(c["only_in_b"], 0);
  EXPECT_DOUBLE_EQ(c["a_summary"]["success"].get<double>(), 4.0 / 6.0);
  EXPECT_DOUBLE_EQ(c["b_summary"]["success"].get<double>(), 3.0 / 6.0);
  EXPECT_DOUBLE_EQ(c["a_summary"]["spl"].get<double>(), (0.8 + 0.6 + 0.5 + 0.4) / 6.0);
  EXPECT_EQ(c["a_summary"]["failure_reasons"]["stopped_too_far"], 1);
  EXPECT_EQ(c["b_summary"]["failure_reasons"]["timeout_target_never_seen"], 1);
  EXPECT_DOUBLE_EQ(c["delta_success"]["mean"].get<double>(), 1.0 / 6.0);
  EXPECT_DOUBLE_EQ(c["delta_spl"]["mean"].get<double>(), (0.0 + 0.3 + 0.5 + 0.4 - 0.7) / 6.0);
  EXPECT_EQ(c["only_a_succeeds"]["episodes"], 2);
  EXPECT_EQ(c["only_a_succeeds"]["ids"], nlohmann::json({"e2", "e3"}));
  EXPECT_EQ(c["only_a_succeeds"]["b_failure_reasons"]["stopped_too_far"], 1);
  EXPECT_EQ(c["only_a_succeeds"]["b_failure_reasons"]["timeout_target_never_seen"], 1);
  EXPECT_EQ(c["only_b_succeeds"]["ids"], nlohmann::json({"e4"}));
  EXPECT_EQ(c["only_b_succeeds"]["a_failure_reasons"]["timeout_target_seen"], 1);
  EXPECT_EQ(c["both_fail"]["episodes"], 1);
  EXPECT_EQ(c["both_fail"]["reasons_a_b"]["stopped_too_far / stopped_too_far"], 1);
  // b fails 3, one of them shared: solving everything else, a leads by 2 of 6.
  EXPECT_DOUBLE_EQ(c["max_success_lead_with_shared_failures"].get<double>(), 2.0 / 6.0);
}

TEST(Comparison, SplitsByStartDistanceAndScene) {
  const TwoRuns runs;
  const auto c = compareRuns(runs.a, runs.b, "A", "B");
  const auto& bins = c["by_start_distance"];
  ASSERT_EQ(bins.size(), 4u);
  EXPECT_EQ(bins[0]["episodes"], 2);  // e0 (2 m), e4 (3 m)
  EXPECT_DOUBLE_EQ(bins[0]["delta_success"]["mean"].get<double>(), -0.5);
  EXPECT_EQ(bins[1]["episodes"], 2);  // e1, e5
  EXPECT_DOUBLE_EQ(bins[1]["delta_spl"]["mean"].get<double>(), 0.15);
  EXPECT_EQ(bins[2]["episodes"], 1);
  EXPECT_EQ(bins[3]["episodes"], 1);
  EXPECT_TRUE(bins[3]["to_m"].is_null());
  ASSERT_EQ(c["by_scene"].size(), 2u);
  EXPECT_EQ(c["by_scene"][0]["scene_id"], "s1");
  EXPECT_EQ(c["by_scene"][0]["a_successes"], 3);
  EXPECT_EQ(c["by_scene"][0]["b_successes"], 2);
  EXPECT_EQ(c["by_scene"][1]["a_successes"], 1);
  EXPECT_EQ(c["by_scene"][1]["b_successes"], 1);
  const std::string md = comparisonMarkdown(c);
  EXPECT_NE(md.find("ΔSR a − b: +16.7"), std::string::npos) << md;
  EXPECT_NE(md.find("| only b succeeds | 1 | timeout_target_seen 1 |"), std::string::npos) << md;
  EXPECT_NE(md.find("while the shared failures stay: 33.3 points"), std::string::npos) << md;
}

TEST(Comparison, IdenticalRunsDifferByNothing) {
  const TwoRuns runs;
  const auto c = compareRuns(runs.b, runs.b, "B", "B");
  EXPECT_DOUBLE_EQ(c["delta_success"]["mean"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(c["delta_spl"]["ci"][1].get<double>(), 0.0);
  EXPECT_EQ(c["only_a_succeeds"]["episodes"], 0);
  EXPECT_DOUBLE_EQ(c["max_success_lead_with_shared_failures"].get<double>(), 0.0);
  EXPECT_EQ(c["changed_episodes"]["episodes"], 0);
  EXPECT_NE(comparisonMarkdown(c).find("Changed episodes (any field of the result differs): 0."),
            std::string::npos);
}

// An episode whose outcome is the same but one of its numbers is not (an agent statistic in
// the last bit, another path length) counts as changed; SR and SPL do not see it.
TEST(Comparison, CountsEpisodesThatChangedInAnyField) {
  const TwoRuns runs;
  std::vector<EpisodeResult> changed = runs.b;
  changed[1].agent_info["sci_mean"] = std::nextafter(0.25, 1.0);  // e4
  changed[3].path_length_m += 1e-12;                               // e2
  const auto c = compareRuns(runs.b, changed, "B", "B2");
  EXPECT_DOUBLE_EQ(c["delta_success"]["mean"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(c["delta_spl"]["mean"].get<double>(), 0.0);
  EXPECT_EQ(c["changed_episodes"]["episodes"], 2);
  EXPECT_EQ(c["changed_episodes"]["ids"], nlohmann::json({"e2", "e4"}));  // in id order
  const std::string md = comparisonMarkdown(c);
  EXPECT_NE(md.find("Changed episodes (any field of the result differs): 2: e2 e4."),
            std::string::npos)
      << md;
}

TEST(Comparison, RunsWithNoEpisodeInCommonAreAnError) {
  const TwoRuns runs;
  const std::vector<EpisodeResult> other{episode("x", "s9", true, 1.0, 1.0)};
  EXPECT_EQ(test::errorOf([&] { compareRuns(runs.a, other, "A", "runs/other"); }),
            "runs/other: no episode in common with A");
}

TEST(Comparison, ReadsEpisodesJsonlAndNamesTheBadLine) {
  const fs::path dir = fs::temp_directory_path() / "sonar_comparison_test";
  fs::create_directories(dir);
  const std::string path = (dir / "episodes.jsonl").string();
  const TwoRuns runs;
  {
    std::ofstream out(path);
    for (const auto& r : runs.b) out << resultToJson(r).dump() << "\n";
  }
  const auto read = readEpisodeResults(path);
  ASSERT_EQ(read.size(), runs.b.size());
  EXPECT_EQ(read[2].episode_id, "e3");
  EXPECT_EQ(read[2].failure_reason, "timeout_target_never_seen");

  {
    std::ofstream out(path, std::ios::app);
    out << R"({"episode_id": "e9"})"
        << "\n";
  }
  const std::string bad = test::errorOf([&] { readEpisodeResults(path); });
  EXPECT_EQ(bad.rfind(path + ": line 7: not an episode result (", 0), 0u) << bad;
  EXPECT_NE(bad.find("scene_id"), std::string::npos) << bad;

  {
    std::ofstream out(path);
    out << resultToJson(runs.b[0]).dump() << "\n" << resultToJson(runs.b[0]).dump() << "\n";
  }
  EXPECT_EQ(test::errorOf([&] { readEpisodeResults(path); }),
            path + ": line 2: episode 'e5' appears twice");
  EXPECT_EQ(test::errorOf([&] { readEpisodeResults((dir / "missing.jsonl").string()); }),
            (dir / "missing.jsonl").string() + ": cannot read");
  fs::remove_all(dir);
}

}  // namespace
}  // namespace sonar::eval
