#include "sonar/eval/dataset.hpp"

#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <fstream>
#include <map>
#include <set>
#include <sstream>

#include "sonar/core/error.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/eval/dataset_maker.hpp"
#include "sonar/eval/dataset_stats.hpp"
#include "sonar/sim/geodesic.hpp"
#include "sonar/sim/scene_check.hpp"
#include "sonar/sim/scene_io.hpp"
#include "test_util.hpp"

namespace sonar::eval {
namespace {

namespace fs = std::filesystem;

TEST(HabitatFrames, PositionAndRotationConversions) {
  EXPECT_EQ(toHabitatPosition({1.0, 2.0, 0.5}), nlohmann::json::array({1.0, 0.5, -2.0}));
  EXPECT_EQ(fromHabitatPosition({1.0, 0.5, -2.0}), Eigen::Vector3d(1.0, 2.0, 0.5));
  // Habitat's identity rotation looks along -z, which is world +y (yaw 90°).
  const auto q = yawToHabitatRotation(M_PI / 2);
  EXPECT_NEAR(q[1].get<double>(), 0.0, 1e-15);
  EXPECT_NEAR(q[3].get<double>(), 1.0, 1e-15);
  for (double yaw : {0.0, 0.3, 1.5, -2.9, 3.1}) {
    const auto r = yawToHabitatRotation(yaw);
    const Eigen::Vector4d v(r[0], r[1], r[2], r[3]);
    EXPECT_NEAR(habitatRotationToYaw(v), yaw, 1e-12);
  }
}

class SmallSplit : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    dir_ = new std::string(::testing::TempDir() + "/small_split");
    SplitSpec spec;
    spec.name = "small";
    spec.house_seeds = {1001, 1002};
    spec.episodes_per_house = 60;
    spec.episode_stream = 7001;
    dataset_ = new EpisodeDataset(makeSplit(spec, *dir_, {}));
    saveDataset(*dataset_, *dir_ + "/small.json.gz");
  }
  static void TearDownTestSuite() {
    delete dataset_;
    delete dir_;
  }
  static std::string* dir_;
  static EpisodeDataset* dataset_;
};
std::string* SmallSplit::dir_ = nullptr;
EpisodeDataset* SmallSplit::dataset_ = nullptr;

TEST_F(SmallSplit, EpisodesAreValidObjectNavEpisodes) {
  ASSERT_EQ(dataset_->episodes.size(), 120u);
  std::map<std::string, int> per_category;
  for (const auto& e : dataset_->episodes) {
    const sim::Scene scene = sim::loadScene(dataset_->base_dir.empty() ? *dir_ + "/" + e.scene_id
                                                                       : dataset_->scenePath(e));
    const sim::CollisionWorld world(scene, {});
    ASSERT_TRUE(world.bodyFits(e.start_position)) << e.episode_id;
    EXPECT_GE(e.geodesic_distance_m, 1.0);
    EXPECT_LE(e.geodesic_distance_m, 30.0);
    const auto& goals = dataset_->goals(e);
    ASSERT_FALSE(goals.empty());
    for (const auto& g : goals) {
      EXPECT_FALSE(g.view_points.empty()) << e.episode_id;
      EXPECT_EQ(g.object_category, e.object_category);
      for (const auto& v : g.view_points) ASSERT_TRUE(world.bodyFits(v));
    }
    ++per_category[e.object_category];
  }
  for (const auto& [cat, n] : per_category) EXPECT_LE(n, 0.2 * 120) << cat;
}

TEST_F(SmallSplit, SaveLoadRoundTrip) {
  const EpisodeDataset back = loadDataset(*dir_ + "/small.json.gz");
  ASSERT_EQ(back.episodes.size(), dataset_->episodes.size());
  for (std::size_t i = 0; i < back.episodes.size(); ++i) {
    const auto& a = dataset_->episodes[i];
    const auto& b = back.episodes[i];
    EXPECT_EQ(a.episode_id, b.episode_id);
    EXPECT_EQ(a.start_position, b.start_position);
    EXPECT_NEAR(a.start_yaw_rad, b.start_yaw_rad, 1e-12);
    EXPECT_EQ(a.object_category, b.object_category);
  }
  EXPECT_EQ(back.goals_by_category.size(), dataset_->goals_by_category.size());
  EXPECT_TRUE(back.goals_by_category.count("house_1001.json_" + back.episodes[0].object_category) ||
              back.goals_by_category.count("house_1002.json_" + back.episodes[0].object_category));
}

TEST_F(SmallSplit, SameSplitTwiceIsByteIdentical) {
  SplitSpec spec;
  spec.name = "small";
  spec.house_seeds = {1001, 1002};
  spec.episodes_per_house = 60;
  spec.episode_stream = 7001;
  const std::string other = ::testing::TempDir() + "/small_split_again";
  saveDataset(makeSplit(spec, other, {}), other + "/small.json.gz");
  EXPECT_EQ(test::fileText(other + "/small.json.gz"), test::fileText(*dir_ + "/small.json.gz"));
  EXPECT_EQ(test::fileText(other + "/scenes/house_1001.json"),
            test::fileText(*dir_ + "/scenes/house_1001.json"));
}

TEST_F(SmallSplit, TruncatedOrMalformedFilesAreRejected) {
  const std::string bytes = test::fileText(*dir_ + "/small.json.gz");
  const std::string cut = *dir_ + "/cut.json.gz";
  std::ofstream(cut, std::ios::binary) << bytes.substr(0, bytes.size() / 2);
  EXPECT_EQ(test::errorOf([&] { loadDataset(cut); }), cut + ": truncated gzip stream");
  auto j = nlohmann::json::parse(core::gzipDecompress(bytes, "x"));
  j["episodes"][4]["start_position"] = {1.0, 2.0};
  const std::string bad = *dir_ + "/bad.json.gz";
  std::ofstream(bad, std::ios::binary) << core::gzipCompress(j.dump());
  EXPECT_EQ(test::errorOf([&] { loadDataset(bad); }),
            bad + ": episodes[4].start_position: expected 3 numbers within 200 m of the origin");
  j = nlohmann::json::parse(core::gzipDecompress(bytes, "x"));
  j["episodes"][0]["object_category"] = "unicorn";
  std::ofstream(bad, std::ios::binary) << core::gzipCompress(j.dump());
  EXPECT_EQ(test::errorOf([&] { loadDataset(bad); }),
            bad + ": episodes[0].object_category: not a goal category");
  j = nlohmann::json::parse(core::gzipDecompress(bytes, "x"));
  j["episodes"][2]["info"]["start_floor"] = 0;
  j["episodes"][2]["info"]["goal_floor"] = 0;
  j["episodes"][2]["info"]["goal_on_start_floor"] = "yes";
  std::ofstream(bad, std::ios::binary) << core::gzipCompress(j.dump());
  EXPECT_EQ(test::errorOf([&] { loadDataset(bad); }),
            bad + ": episodes[2].info.goal_on_start_floor: expected true or false");
}

TEST(Splits, FixedSplitsAndSizes) {
  EXPECT_EQ(splitSpec("val").house_seeds.size(), 11u);
  EXPECT_EQ(splitSpec("val").episodes_per_house, 200);
  EXPECT_EQ(splitSpec("val_mini").keep_first, 20);
  EXPECT_EQ(splitSpec("dev").house_seeds.size(), 11u);
  for (auto s : splitSpec("val").house_seeds) {
    for (auto t : splitSpec("train").house_seeds) ASSERT_NE(s, t);
  }
  EXPECT_THROW(splitSpec("test"), core::InputError);
  EXPECT_EQ(splitSpec("val").profile, "default");
  EXPECT_EQ(splitSpec("val").detector, "default");
}

TEST(Splits, AHardSplitRegeneratesByteIdenticallyAndItsStatisticsAddUp) {
  SplitSpec spec = splitSpec("dev_hard");
  spec.house_seeds.resize(2);
  spec.episodes_per_house = 10;
  const std::string a = ::testing::TempDir() + "/hard_a", b = ::testing::TempDir() + "/hard_b";
  const EpisodeDataset ds = makeSplit(spec, a, {});
  saveDataset(ds, a + "/d.json.gz");
  saveDataset(makeSplit(spec, b, {}), b + "/d.json.gz");
  EXPECT_EQ(test::fileText(a + "/d.json.gz"), test::fileText(b + "/d.json.gz"));
  EXPECT_EQ(test::fileText(a + "/scenes/house_3001.json"),
            test::fileText(b + "/scenes/house_3001.json"));
  EXPECT_EQ(ds.info["profile"], "mp3d");
  EXPECT_EQ(ds.info["detector"], "realistic");

  const EpisodeDataset loaded = loadDataset(a + "/d.json.gz");
  const nlohmann::json st = datasetStatistics(loaded);
  EXPECT_EQ(st["episodes"], 20);
  EXPECT_EQ(st["scenes"], 2);
  EXPECT_EQ(st["profile"], "mp3d");
  double sum = 0.0;
  std::set<std::string> categories;
  for (const auto& e : loaded.episodes) {
    sum += e.geodesic_distance_m;
    categories.insert(e.object_category);
  }
  EXPECT_NEAR(st["geodesic_start_m"]["mean"].get<double>(), sum / 20.0, 1e-9);
  EXPECT_EQ(st["categories"].get<std::size_t>(), categories.size());
  const double area0 =
      sim::sceneInfo(sim::loadScene(a + "/scenes/house_3001.json"))["navigable_area_m2"];
  const double area1 =
      sim::sceneInfo(sim::loadScene(a + "/scenes/house_3002.json"))["navigable_area_m2"];
  EXPECT_NEAR(st["navigable_area_m2"]["mean"].get<double>(), 0.5 * (area0 + area1), 1e-9);
  EXPECT_GE(st["navigable_area_m2"]["min"].get<double>(), 120.0);
  EXPECT_GE(st["rooms"]["min"].get<double>(), 14.0);
}

TEST(Splits, HardSplitsUseTheMp3dProfileAndRealisticPerception) {
  EXPECT_EQ(splitSpec("val_hard").house_seeds.size(), 11u);
  EXPECT_EQ(splitSpec("val_hard").episodes_per_house, 200);
  EXPECT_EQ(splitSpec("val_hard").keep_first, 0);
  EXPECT_EQ(splitSpec("val_hard_mini").keep_first, 20);
  EXPECT_EQ(splitSpec("val_hard_mini").house_seeds, splitSpec("val_hard").house_seeds);
  EXPECT_GE(splitSpec("train_hard").house_seeds.size(), 100u);
  const auto train = splitSpec("train_hard").house_seeds;
  std::set<std::uint64_t> train_set(train.begin(), train.end());
  // dev_hard tunes on train houses with other episodes; val_hard shares no house with either
  // benchmark's training houses.
  for (auto s : splitSpec("dev_hard").house_seeds) EXPECT_TRUE(train_set.count(s));
  EXPECT_NE(splitSpec("dev_hard").episode_stream, splitSpec("train_hard").episode_stream);
  for (auto s : splitSpec("val_hard").house_seeds) {
    EXPECT_FALSE(train_set.count(s));
    for (auto t : splitSpec("train").house_seeds) EXPECT_NE(s, t);
    for (auto t : splitSpec("val").house_seeds) EXPECT_NE(s, t);
  }
  for (const char* name : {"val_hard", "val_hard_mini", "train_hard", "dev_hard"}) {
    EXPECT_EQ(splitSpec(name).profile, "mp3d") << name;
    EXPECT_EQ(splitSpec(name).detector, "realistic") << name;
  }
  // The multi-floor splits: mp3d houses of 2-3 storeys, on seeds of their own.
  for (const char* name : {"val_floors", "val_floors_mini", "train_floors", "dev_floors"}) {
    EXPECT_EQ(splitSpec(name).profile, "mp3d") << name;
    EXPECT_TRUE(splitSpec(name).multi_floor) << name;
  }
  EXPECT_FALSE(splitSpec("val_hard").multi_floor);
  EXPECT_EQ(splitSpec("val_floors_mini").keep_first, 20);
  const auto floors_train = splitSpec("train_floors").house_seeds;
  for (auto s : splitSpec("val_floors").house_seeds) {
    EXPECT_EQ(std::count(floors_train.begin(), floors_train.end(), s), 0);
    EXPECT_EQ(std::count(train.begin(), train.end(), s), 0);
  }
  for (auto s : splitSpec("dev_floors").house_seeds)
    EXPECT_EQ(std::count(floors_train.begin(), floors_train.end(), s), 1);
  EXPECT_EQ(splitNames().size(), 12u);
  for (const auto& name : splitNames()) EXPECT_EQ(splitSpec(name).name, name);
  EXPECT_EQ(test::errorOf([] { splitSpec("hard"); }),
            "--split: expected one of val, val_mini, train, dev, val_hard, val_hard_mini, "
            "train_hard, dev_hard, val_floors, val_floors_mini, train_floors, dev_floors, got "
            "'hard'");
}

}  // namespace
}  // namespace sonar::eval
