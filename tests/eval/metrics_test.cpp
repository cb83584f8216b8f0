#include "sonar/eval/metrics.hpp"

#include <gtest/gtest.h>

#include "test_util.hpp"

namespace sonar::eval {
namespace {

TEST(Metrics, SuccessfulShortestPathHasSplOne) {
  const auto s = scoreEpisode(5.0, 5.0, 0.05, true);
  EXPECT_TRUE(s.success);
  EXPECT_DOUBLE_EQ(s.spl, 1.0);
  EXPECT_DOUBLE_EQ(s.soft_spl, 1.0 - 0.05 / 5.0);
  EXPECT_DOUBLE_EQ(s.dts, 0.05);
}

TEST(Metrics, DetourHalvesSpl) {
  // A 5 m episode walked in 10 m, stopping 0.08 m from a view point.
  const auto s = scoreEpisode(5.0, 10.0, 0.08, true);
  EXPECT_TRUE(s.success);
  EXPECT_DOUBLE_EQ(s.spl, 0.5);
  EXPECT_DOUBLE_EQ(s.soft_spl, (1.0 - 0.08 / 5.0) * 0.5);
}

TEST(Metrics, SuccessNeedsStopAndTheRadius) {
  EXPECT_FALSE(scoreEpisode(5.0, 4.0, 0.05, false).success);  // never called STOP
  EXPECT_FALSE(scoreEpisode(5.0, 4.0, 0.11, true).success);   // stopped too far
  EXPECT_TRUE(scoreEpisode(5.0, 4.9, 0.1, true).success);     // exactly at the radius
  const auto s = scoreEpisode(4.0, 3.0, 1.0, false);
  EXPECT_DOUBLE_EQ(s.spl, 0.0);
  // Shorter path than d0 cannot happen for a real agent, but SoftSPL caps efficiency at 1.
  EXPECT_DOUBLE_EQ(s.soft_spl, 0.75);
}

TEST(Metrics, SoftSplIsZeroWhenEndingFartherThanTheStart) {
  EXPECT_DOUBLE_EQ(scoreEpisode(3.0, 12.0, 4.5, true).soft_spl, 0.0);
}

TEST(Metrics, FailureReasons) {
  EXPECT_EQ(failureReason(true, true, false, true), "success");
  EXPECT_EQ(failureReason(false, true, false, true), "stopped_too_far");
  EXPECT_EQ(failureReason(false, false, true, true), "stuck");
  EXPECT_EQ(failureReason(false, false, false, true), "timeout_target_seen");
  EXPECT_EQ(failureReason(false, false, false, false), "timeout_target_never_seen");
}

TEST(Metrics, IntervalsMatchKnownValues) {
  const auto w = wilsonInterval(50, 100);
  EXPECT_NEAR(w.first, 0.4038, 1e-4);
  EXPECT_NEAR(w.second, 0.5962, 1e-4);
  const auto z = wilsonInterval(0, 20);
  EXPECT_DOUBLE_EQ(z.first, 0.0);
  EXPECT_NEAR(z.second, 0.1611, 1e-4);
  const auto m = meanInterval({1.0, 2.0, 3.0, 4.0});
  EXPECT_NEAR(0.5 * (m.first + m.second), 2.5, 1e-12);
  EXPECT_NEAR(m.second - 2.5, 1.959963984540054 * std::sqrt((5.0 / 3.0) / 4.0), 1e-12);
}

TEST(Metrics, SummaryAggregatesAndIsOrderIndependent) {
  std::vector<EpisodeResult> rs(3);
  rs[0].episode_id = "a";
  rs[0].object_category = "bed";
  rs[0].scores = scoreEpisode(4.0, 8.0, 0.0, true);
  rs[0].failure_reason = "success";
  rs[0].steps = 40;
  rs[1].episode_id = "b";
  rs[1].object_category = "bed";
  rs[1].scores = scoreEpisode(4.0, 9.0, 2.0, false);
  rs[1].failure_reason = "timeout_target_seen";
  rs[1].steps = 500;
  rs[2].episode_id = "c";
  rs[2].object_category = "sink";
  rs[2].scores = scoreEpisode(2.0, 2.0, 0.05, true);
  rs[2].failure_reason = "success";
  rs[2].steps = 9;
  const auto s = summarize(rs, "test", {});
  EXPECT_EQ(s["episodes"], 3);
  EXPECT_NEAR(s["success"].get<double>(), 2.0 / 3.0, 1e-12);
  EXPECT_NEAR(s["spl"].get<double>(), (0.5 + 0.0 + 1.0) / 3.0, 1e-12);
  EXPECT_NEAR(s["per_category"]["bed"]["success"].get<double>(), 0.5, 1e-12);
  EXPECT_EQ(s["failure_reasons"]["success"], 2);
  std::reverse(rs.begin(), rs.end());
  EXPECT_EQ(summarize(rs, "test", {}).dump(), s.dump());
  EXPECT_NE(summaryMarkdown(s).find("| sink | 1 | 1.000 | 1.000 |"), std::string::npos);
}

TEST(Metrics, FailureAnatomySeparatesFalsePositiveStopsFromShortStopsAndTimeouts) {
  std::vector<EpisodeResult> rs(5);
  const char* ids[] = {"a", "b", "c", "d", "e"};
  for (int i = 0; i < 5; ++i) {
    rs[i].episode_id = ids[i];
    rs[i].object_category = "bed";
  }
  rs[0].scores = scoreEpisode(4.0, 4.0, 0.05, true);  // success
  rs[0].stop_called = true;
  rs[1].scores = scoreEpisode(4.0, 4.0, 0.6, true);  // STOP in front of the bed, short
  rs[1].stop_called = true;
  rs[2].scores = scoreEpisode(4.0, 4.0, 1.0 + 1e-6, true);  // STOP just past the radius
  rs[2].stop_called = true;
  rs[3].scores = scoreEpisode(4.0, 9.0, 6.0, false);  // ran out of steps
  rs[3].failure_reason = "timeout_target_never_seen";
  rs[4].scores = scoreEpisode(4.0, 1.0, 3.0, false);
  rs[4].failure_reason = "stuck";
  EXPECT_FALSE(isFalsePositiveStop(rs[0]));
  EXPECT_FALSE(isFalsePositiveStop(rs[1]));
  EXPECT_TRUE(isFalsePositiveStop(rs[2]));
  EXPECT_FALSE(isFalsePositiveStop(rs[3]));
  const auto a = summarize(rs, "test", {})["failure_anatomy"];
  EXPECT_DOUBLE_EQ(a["false_positive_stop"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(a["stop_short_of_goal"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(a["timeout"].get<double>(), 0.2);
  EXPECT_DOUBLE_EQ(a["stuck"].get<double>(), 0.2);
}

TEST(Metrics, ResultLineRoundTripsAndOldLinesStillParse) {
  EpisodeResult r;
  r.episode_id = "house_1_3";
  r.scene_id = "scenes/house_1.json";
  r.object_category = "sink";
  r.scores = scoreEpisode(4.0, 5.0, 0.3, true);
  r.steps = 41;
  r.path_length_m = 5.0;
  r.geodesic_start_m = 4.0;
  r.collisions = 2;
  r.stop_called = true;
  r.target_seen = true;
  r.end_x_m = 1.25;
  r.end_y_m = -3.5;
  r.end_yaw_deg = -120.0;
  r.target_in_view_at_end = true;
  r.failure_reason = "stopped_too_far";
  r.agent_info = {{"locks", 1}};
  nlohmann::json line = resultToJson(r);
  const EpisodeResult back = resultFromJson(line);
  EXPECT_EQ(resultToJson(back), line);
  EXPECT_DOUBLE_EQ(back.end_yaw_deg, -120.0);
  EXPECT_TRUE(back.target_in_view_at_end);
  // A line written before end_pose was recorded.
  line.erase("end_pose");
  line.erase("target_in_view_at_end");
  const EpisodeResult old = resultFromJson(line);
  EXPECT_DOUBLE_EQ(old.end_x_m, 0.0);
  EXPECT_FALSE(old.target_in_view_at_end);
  EXPECT_EQ(old.failure_reason, "stopped_too_far");
}

// Found by the results fuzzer: "steps": 1e30 reached nlohmann's float-to-int conversion, which is
// undefined for a value an int cannot hold. Counts must be integers in an int's range.
TEST(Metrics, ResultLinesWithCountsNoIntHoldsAreRejectedByLine) {
  EpisodeResult r;
  r.episode_id = "house_1_3";
  r.scene_id = "scenes/house_1.json";
  r.object_category = "sink";
  r.failure_reason = "success";
  r.lock_anatomy = {{"confirmed", {{"at_goal", 1}, {"elsewhere", 0}}}};
  const nlohmann::json good = resultToJson(r);
  EXPECT_EQ(resultFromLine(good.dump(), "e.jsonl", 1).lock_anatomy, r.lock_anatomy);
  const auto errorWith = [&](const char* key, const nlohmann::json& value) {
    nlohmann::json bad = good;
    bad[key] = value;
    return sonar::test::errorOf([&] { resultFromLine(bad.dump(), "e.jsonl", 7); });
  };
  const std::string count = "expected a count (an integer from 0 to 2147483647))";
  EXPECT_EQ(errorWith("steps", 1e30), "e.jsonl: line 7: not an episode result (steps: " + count);
  EXPECT_EQ(errorWith("steps", 3.5), "e.jsonl: line 7: not an episode result (steps: " + count);
  EXPECT_EQ(errorWith("collisions", -1),
            "e.jsonl: line 7: not an episode result (collisions: " + count);
  EXPECT_EQ(errorWith("steps", 4294967296LL),
            "e.jsonl: line 7: not an episode result (steps: " + count);
  EXPECT_EQ(errorWith("lock_anatomy", {{"confirmed", {{"at_goal", 1e30}}}}),
            "e.jsonl: line 7: not an episode result (lock_anatomy.confirmed.at_goal: " + count);
  EXPECT_EQ(errorWith("lock_anatomy", {{"confirmed", 2}}),
            "e.jsonl: line 7: not an episode result (lock_anatomy.confirmed: expected an object)");
  EXPECT_EQ(errorWith("spl", true),
            "e.jsonl: line 7: not an episode result (spl: expected a number)");
}

}  // namespace
}  // namespace sonar::eval
