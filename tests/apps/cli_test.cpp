// End-to-end tests of the sonar CLI: exit codes, one-line errors, files written or not.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <unistd.h>
#include <algorithm>
#include <array>
#include <csignal>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <map>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

#include "apps/cli_run.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/core/json_reader.hpp"
#include "sonar/prediction/map_encoding.hpp"

namespace {

namespace fs = std::filesystem;

using sonar::test::CliRun;
using sonar::test::countLines;
using sonar::test::fileText;
using sonar::test::lines;
using sonar::test::run;

TEST(Cli, UnknownFlagExitsTwoWithOneLine) {
  const CliRun r = run("scene generate --seed 1 --out /tmp/x.json --colour blue");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--colour"), std::string::npos) << r.err;
}

TEST(Cli, GenerateAndCheckAMultiFloorHouse) {
  const std::string dir = ::testing::TempDir() + "/cli_floors";
  fs::create_directories(dir);
  const std::string scene = dir + "/floors.json";
  const CliRun gen = run("scene generate --seed 4 --floors 2 --out " + scene);
  ASSERT_EQ(gen.status, 0) << gen.err;
  EXPECT_NE(gen.err.find("2 floors"), std::string::npos) << gen.err;
  const CliRun info = run("scene info " + scene);
  ASSERT_EQ(info.status, 0) << info.err;
  EXPECT_EQ(nlohmann::json::parse(info.out)["floors"], 2);
  const CliRun check = run("scene check " + scene);
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_EQ(
      run("render --scene " + scene + " --x 1 --y 1 --yaw 0 --floor 1 --out " + dir + "/r").status,
      0);
  const CliRun bad_floor =
      run("render --scene " + scene + " --x 1 --y 1 --yaw 0 --floor 2 --out " + dir + "/r");
  EXPECT_EQ(bad_floor.status, 2);
  EXPECT_EQ(bad_floor.err, "sonar: --floor: expected a floor of the scene, 0 to 1\n");
  EXPECT_EQ(run("scene topdown " + scene + " --floor 1 --out " + dir + "/top1.png").status, 0);
  EXPECT_TRUE(fs::exists(dir + "/top1.png"));
  const CliRun bad_top = run("scene topdown " + scene + " --floor 2 --out " + dir + "/top2.png");
  EXPECT_EQ(bad_top.status, 2);
  EXPECT_EQ(bad_top.err, "sonar: --floor: expected a floor of the scene, 0 to 1\n");
  EXPECT_FALSE(fs::exists(dir + "/top2.png"));
  const CliRun bad = run("scene generate --seed 4 --floors 4 --out " + dir + "/no.json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "sonar: --floors: expected 1, 2 or 3\n");
  EXPECT_FALSE(fs::exists(dir + "/no.json"));
}

TEST(Cli, GenerateInfoCheckTopdown) {
  const std::string dir = ::testing::TempDir() + "/cli_house";
  fs::create_directories(dir);
  const std::string scene = dir + "/house.json";
  ASSERT_EQ(run("scene generate --seed 5 --out " + scene).status, 0);
  ASSERT_TRUE(fs::exists(scene));

  const CliRun info = run("scene info " + scene + " --out " + dir + "/info.json");
  ASSERT_EQ(info.status, 0) << info.err;
  const auto j = nlohmann::json::parse(info.out);
  for (const char* key : {"rooms", "objects", "floor_area_m2", "navigable_area_m2"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_GT(j["navigable_area_m2"].get<double>(), 10.0);
  EXPECT_LT(j["navigable_area_m2"].get<double>(), j["floor_area_m2"].get<double>());
  EXPECT_TRUE(fs::exists(dir + "/info.json"));

  const CliRun check = run("scene check " + scene);
  EXPECT_EQ(check.status, 0) << check.out;
  EXPECT_TRUE(nlohmann::json::parse(check.out)["valid"].get<bool>());

  ASSERT_EQ(run("scene topdown " + scene + " --out " + dir + "/house.png").status, 0);
  EXPECT_GT(fs::file_size(dir + "/house.png"), 10000u);
}

TEST(Cli, MalformedSceneIsRejectedNamingFileAndField) {
  const std::string dir = ::testing::TempDir() + "/cli_bad";
  fs::create_directories(dir);
  const std::string good = dir + "/good.json";
  ASSERT_EQ(run("scene generate --seed 2 --out " + good).status, 0);
  std::ifstream in(good);
  auto j = nlohmann::json::parse(in);
  j["objects"][3]["size"] = {1.0, "wide", 1.0};
  const std::string bad = dir + "/house.json";
  std::ofstream(bad) << j.dump();
  for (const char* cmd : {"scene info ", "scene check ", "scene topdown "}) {
    const CliRun r = run(std::string(cmd) + bad +
                         (std::string(cmd) == "scene topdown " ? " --out " + dir + "/t.png" : ""));
    EXPECT_EQ(r.status, 2) << cmd;
    EXPECT_EQ(r.err,
              "sonar: " + bad + ": objects[3].size: expected 3 positive numbers of at most 400 m\n")
        << cmd;
  }
  EXPECT_FALSE(fs::exists(dir + "/t.png"));  // nothing half-written
}

TEST(Cli, UnwritableOutputLeavesNothing) {
  const CliRun r = run("scene generate --seed 1 --out /nonexistent/dir/house.json");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1);
  EXPECT_NE(r.err.find("--out"), std::string::npos);
}

TEST(Cli, CheckFailsForSealedRoom) {
  const std::string dir = ::testing::TempDir() + "/cli_sealed";
  fs::create_directories(dir);
  const std::string path = dir + "/house.json";
  ASSERT_EQ(run("scene generate --seed 8 --out " + path).status, 0);
  std::ifstream in(path);
  auto j = nlohmann::json::parse(in);
  for (auto& w : j["walls"]) w["openings"] = nlohmann::json::array();  // close every door
  std::ofstream(path) << j.dump();
  const CliRun r = run("scene check " + path);
  EXPECT_EQ(r.status, 1);
  EXPECT_FALSE(nlohmann::json::parse(r.out)["valid"].get<bool>());
}

}  // namespace

namespace {

TEST(Cli, RenderWritesTheThreeImagesAndTiming) {
  const std::string dir = ::testing::TempDir() + "/cli_render";
  fs::create_directories(dir);
  const std::string scene = dir + "/house.json";
  ASSERT_EQ(run("scene generate --seed 1 --out " + scene).status, 0);
  const CliRun r =
      run("render --scene " + scene + " --x 18.0 --y 2.0 --yaw 60 --out " + dir + "/view");
  ASSERT_EQ(r.status, 0) << r.err;
  EXPECT_NE(r.out.find(" ms "), std::string::npos);
  for (const char* f : {"rgb.png", "depth.png", "semantic.png"}) {
    EXPECT_GT(fs::file_size(dir + "/view/" + f), 1000u) << f;
  }
  const CliRun bad = run("render --scene " + scene +
                         " --x 18.0 --y 2.0 --yaw 60 --threads 0 --out " + dir + "/v2");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1);
  EXPECT_FALSE(fs::exists(dir + "/v2/rgb.png"));
}

TEST(Cli, BenchRenderReportsFramesPerSecond) {
  const CliRun r = run("bench render --frames 5 --houses 1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* key : {"width", "height", "frames", "fps_1_thread", "fps_2_threads"}) {
    EXPECT_TRUE(j.contains(key)) << key;
  }
  EXPECT_EQ(j["frames"].get<int>(), 5);
  EXPECT_GT(j["fps_2_threads"].get<double>(), 1.0);
  // The reference: Embree alone is faster than the whole render, which also shades and writes.
  EXPECT_GT(j["bare_embree_mrays_per_s"].get<double>(),
            j["render_mrays_per_s_2_threads"].get<double>());
  EXPECT_GT(j["efficiency"].get<double>(), 0.05);
  EXPECT_LT(j["efficiency"].get<double>(), 1.0);
}

TEST(Cli, BenchAllWritesEveryFigureAndComparesWithAnEarlierRun) {
  const std::string dir = ::testing::TempDir() + "/cli_bench_all";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const CliRun a = run("bench all --quick --out " + dir + "/a.json");
  ASSERT_EQ(a.status, 0) << a.err;
  const auto j = nlohmann::json::parse(fileText(dir + "/a.json"));
  for (const char* key :
       {"render.fps_2_threads", "render.bare_embree_mrays_per_s", "render.efficiency",
        "step.step_ms_median", "map.map_update_ms_median", "eval.episodes_per_hour",
        "eval.steps_per_s", "tpm.tpm_inference_ms_median"}) {
    const std::string k = key;
    const std::string section = k.substr(0, k.find('.')), name = k.substr(k.find('.') + 1);
    ASSERT_TRUE(j.contains(section) && j[section].contains(name)) << key;
    EXPECT_GT(j[section][name].get<double>(), 0.0) << key;
  }
  EXPECT_GE(j["eval"]["episodes"].get<int>(), 1);
  EXPECT_GE(j["eval"]["steps"].get<int>(), j["eval"]["episodes"].get<int>());
  const CliRun b = run("bench all --quick --out " + dir + "/b.json --compare " + dir + "/a.json");
  ASSERT_EQ(b.status, 0) << b.err;
  EXPECT_NE(b.out.find("compared with " + dir + "/a.json"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("render.fps_2_threads"), std::string::npos) << b.out;
  EXPECT_NE(b.out.find("eval.episodes_per_hour"), std::string::npos) << b.out;
  // A bad earlier run fails before any timing, with one line naming the file; nothing written.
  std::ofstream(dir + "/bad.json") << "{\"render\": ";
  const CliRun bad =
      run("bench all --quick --out " + dir + "/c.json --compare " + dir + "/bad.json");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1) << bad.err;
  EXPECT_NE(bad.err.find(dir + "/bad.json"), std::string::npos) << bad.err;
  EXPECT_FALSE(fs::exists(dir + "/c.json"));
}

}  // namespace

namespace {

TEST(Cli, DatasetMakeValAndValMini) {
  const std::string dir = ::testing::TempDir() + "/cli_datasets";
  const CliRun mini = run("dataset make --split val_mini --out " + dir + "/mini");
  ASSERT_EQ(mini.status, 0) << mini.err;
  EXPECT_NE(mini.out.find(": 220 episodes in 11 houses"), std::string::npos) << mini.out;
  const CliRun val = run("dataset make --split val --out " + dir + "/val");
  ASSERT_EQ(val.status, 0) << val.err;
  EXPECT_NE(val.out.find(": 2200 episodes in 11 houses"), std::string::npos) << val.out;
  const CliRun again = run("dataset make --split val_mini --out " + dir + "/mini2");
  ASSERT_EQ(again.status, 0);
  EXPECT_EQ(fileText(dir + "/mini/val_mini.json.gz"), fileText(dir + "/mini2/val_mini.json.gz"));
  const CliRun bad = run("dataset make --split test --out " + dir + "/x");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err,
            "sonar: --split: expected one of val, val_mini, train, dev, val_hard, val_hard_mini, "
            "train_hard, dev_hard, val_floors, val_floors_mini, train_floors, dev_floors, got "
            "'test'\n");
}

// The hard benchmark's command contract: val_hard_mini is written where the checks look, and
// its evaluations use the realistic detector and the mp3d relatedness unless told otherwise.
TEST(Cli, HardSplitDatasetAndItsDefaultPerception) {
  const std::string dir = ::testing::TempDir() + "/cli_hard";
  const CliRun make = run("dataset make --split val_hard_mini --out " + dir);
  ASSERT_EQ(make.status, 0) << make.err;
  EXPECT_NE(make.out.find(": 220 episodes in 11 houses"), std::string::npos) << make.out;
  EXPECT_TRUE(fs::exists(dir + "/scenes/house_4001.json"));
  const CliRun info = run("scene info " + dir + "/scenes/house_4001.json");
  ASSERT_EQ(info.status, 0) << info.err;
  const double navigable = nlohmann::json::parse(info.out)["navigable_area_m2"].get<double>();
  EXPECT_GE(navigable, 120.0);
  EXPECT_LE(navigable, 450.0);
  const std::string dataset = dir + "/val_hard_mini.json.gz";
  const CliRun stats = run("dataset stats " + dataset);
  ASSERT_EQ(stats.status, 0) << stats.err;
  EXPECT_EQ(nlohmann::json::parse(stats.out)["episodes"], 220);

  auto agent_config = [&](const std::string& flags, const std::string& out) {
    const CliRun ev = run("eval --dataset " + dataset + " --agent frontier --episodes 1 " +
                          "--max-steps 3 --no-progress --video none " + flags + " --out " + out);
    EXPECT_EQ(ev.status, 0) << ev.err;
    return nlohmann::json::parse(fileText(out + "/run.json"))["agent_config"];
  };
  const auto realistic = agent_config("", dir + "/run_default");
  EXPECT_EQ(realistic["detector"], "realistic");
  EXPECT_EQ(realistic["profile"], "mp3d");
  EXPECT_EQ(agent_config("--detector clean", dir + "/run_clean")["detector"], "clean");
  const CliRun bad = run("dataset stats " + dir + "/missing.json.gz");
  EXPECT_EQ(bad.status, 2);
}

TEST(Cli, EvalKilledMidwayThenResumedGivesTheSameSummary) {
  const std::string dir = ::testing::TempDir() + "/cli_kill";
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  const std::string ds = dir + "/val_mini.json.gz";
  const std::string common = "eval --dataset " + ds +
                             " --agent random --episodes 8 --max-steps 120 --seed 3 --no-progress";
  ASSERT_EQ(run(common + " --out " + dir + "/full").status, 0);
  // Start the same run in the background and kill it hard once two episodes are written.
  const std::string out = dir + "/killed";
  fs::remove_all(out);  // a previous run of this test must not count
  fs::create_directories(out);
  const std::string bg = std::string(SONAR_BINARY) + " " + common + " --jobs 2 --out " + out +
                         " >/dev/null 2>&1 & echo $!";
  FILE* p = popen(bg.c_str(), "r");
  int pid = 0;
  ASSERT_EQ(fscanf(p, "%d", &pid), 1);
  pclose(p);
  for (int i = 0; i < 600 && countLines(out + "/episodes.jsonl") < 2; ++i) usleep(50000);
  ::kill(pid, SIGKILL);
  usleep(100000);
  const std::size_t before = countLines(out + "/episodes.jsonl");
  EXPECT_GE(before, 2u);
  EXPECT_LT(before, 8u);
  const CliRun resumed = run(common + " --jobs 2 --resume --out " + out);
  ASSERT_EQ(resumed.status, 0) << resumed.err;
  std::ifstream fa(dir + "/full/summary.json"), fb(out + "/summary.json");
  auto ja = nlohmann::json::parse(fa), jb = nlohmann::json::parse(fb);
  EXPECT_EQ(ja.dump(), jb.dump());
  EXPECT_EQ(countLines(out + "/episodes.jsonl"), 8u);
}

TEST(Cli, EvalRejectsBadInputWithOneLine) {
  const std::string dir = ::testing::TempDir() + "/cli_eval_bad";
  fs::create_directories(dir);
  std::ofstream(dir + "/broken.json.gz") << "not gzip at all";
  const CliRun a =
      run("eval --dataset " + dir + "/broken.json.gz --agent random --out " + dir + "/o");
  EXPECT_EQ(a.status, 2);
  EXPECT_EQ(a.err, "sonar: " + dir + "/broken.json.gz: not a valid gzip stream\n");
  const CliRun b =
      run("eval --dataset " + dir + "/broken.json.gz --agent teleporter --out " + dir + "/o");
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(lines(b.err), 1);
  EXPECT_NE(b.err.find("--agent"), std::string::npos);
  EXPECT_FALSE(fs::exists(dir + "/o/summary.json"));
  // A number beyond a double's range (found by dataset_fuzzer) is an exit-2 error, not a crash.
  const std::string huge =
      std::string(SONAR_SOURCE_DIR) + "/fuzz/corpus/dataset/crash-number-overflow.json";
  const CliRun c = run("eval --dataset " + huge + " --agent random --out " + dir + "/o");
  EXPECT_EQ(c.status, 2);
  EXPECT_EQ(c.err, "sonar: " + huge + ": invalid JSON: a number is too large for a double\n");
  EXPECT_FALSE(fs::exists(dir + "/o/summary.json"));
}

}  // namespace

namespace {

TEST(Cli, PerceiveOneFrameAndStats) {
  const std::string dir = ::testing::TempDir() + "/cli_perceive";
  fs::create_directories(dir);
  ASSERT_EQ(run("scene generate --seed 1 --out " + dir + "/house.json").status, 0);
  const CliRun one =
      run("perceive --scene " + dir +
          "/house.json --x 18.4 --y 8.0 --yaw 200 --target sofa --out " + dir + "/frame");
  ASSERT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("VLM S(sofa) = "), std::string::npos);
  EXPECT_GT(fs::file_size(dir + "/frame/detections.png"), 10000u);
  const auto j = nlohmann::json::parse(std::ifstream(dir + "/frame/detections.json"));
  EXPECT_FALSE(j["detections"].empty());
  const CliRun bad =
      run("perceive --scene " + dir +
          "/house.json --x 18.4 --y 8.0 --yaw 200 --target dragon --out " + dir + "/f2");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(bad.err, "sonar: --target: not a goal category: 'dragon'\n");
  const CliRun stats = run("perceive --stats --split val --frames 22 --out " + dir + "/stats.json");
  ASSERT_EQ(stats.status, 0) << stats.err;
  const auto s = nlohmann::json::parse(std::ifstream(dir + "/stats.json"));
  for (const char* key : {"recall_near", "precision_conf_gt_0_7", "precision_all"}) {
    EXPECT_TRUE(s["detector"].contains(key)) << key;
  }
  EXPECT_TRUE(s["vlm"].contains("auc_visible"));
  EXPECT_EQ(s["frames"], 22);
}

}  // namespace

namespace {

TEST(Cli, MapTourOfSeedOneHouse) {
  const std::string dir = ::testing::TempDir() + "/cli_map";
  fs::create_directories(dir);
  ASSERT_EQ(run("scene generate --seed 1 --out " + dir + "/house.json").status, 0);
  // Clean detector: labelled cells agree with the footprints of objects seen from <= 3 m.
  ASSERT_EQ(run("map --scene " + dir + "/house.json --preset clean --out " + dir + "/clean").status,
            0);
  const auto clean = nlohmann::json::parse(std::ifstream(dir + "/clean/map_stats.json"));
  int checked = 0;
  for (const auto& [label, row] : clean["per_label"].items()) {
    if (!row.contains("iou") || row["gt_cells"].get<int>() < 20) continue;
    EXPECT_GE(row["iou"].get<double>(), 0.5) << label;
    ++checked;
  }
  EXPECT_GE(checked, 15);
  EXPECT_GT(fs::file_size(dir + "/clean/semantic_multi.png"), 1000u);
  // Default detector: cells with confidence > 0.7 are mostly right.
  ASSERT_EQ(
      run("map --scene " + dir + "/house.json --preset default --out " + dir + "/default").status,
      0);
  const auto noisy = nlohmann::json::parse(std::ifstream(dir + "/default/map_stats.json"));
  EXPECT_GE(noisy["precision_conf_gt_0_7"].get<double>(), 0.85);
  EXPECT_LT(noisy["precision_conf_gt_0_7"].get<double>(),
            clean["precision_conf_gt_0_7"].get<double>());
}

TEST(Cli, BenchMapReportsMedianAndP90) {
  const CliRun r = run("bench map --frames 20 --houses 1");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  EXPECT_TRUE(j.contains("map_update_ms_median"));
  EXPECT_TRUE(j.contains("map_update_ms_p90"));
  EXPECT_EQ(j["frames"], 20);
}

}  // namespace

namespace {

TEST(Cli, TpmMakeDataTrainEvaluateSmoke) {
  const std::string dir = ::testing::TempDir() + "/cli_tpm";
  fs::create_directories(dir);
  const CliRun data =
      run("tpm make-data --split val --houses 1 --steps 60 --every 6 --out " + dir + "/tiny.bin");
  ASSERT_EQ(data.status, 0) << data.err;
  const CliRun train = run("tpm train --data " + dir + "/tiny.bin --val " + dir +
                           "/tiny.bin --epochs 2 --out " + dir + "/model");
  ASSERT_EQ(train.status, 0) << train.err;
  for (const char* f : {"tpm.pt", "manifest.json", "loss.csv", "loss.png"})
    EXPECT_TRUE(fs::exists(dir + "/model/" + f)) << f;
  const CliRun ev =
      run("tpm evaluate --data " + dir + "/tiny.bin --checkpoint " + dir + "/model/tpm.pt");
  ASSERT_EQ(ev.status, 0) << ev.err;
  const auto j = nlohmann::json::parse(ev.out);
  for (const char* key : {"tpm_median_error_m", "baselines", "best_baseline_median_error_m"})
    EXPECT_TRUE(j.contains(key)) << key;
  const CliRun bad =
      run("tpm evaluate --data " + dir + "/tiny.bin --checkpoint " + dir + "/tiny.bin");
  EXPECT_EQ(bad.status, 2);
  EXPECT_EQ(lines(bad.err), 1);
}

TEST(Cli, TpmDataFromAHardSplitWithAnotherCropTrainsAndEvaluates) {
  // The second dev_hard house (mp3d profile, realistic detector) at 0.6 m per TPM cell.
  const std::string dir = ::testing::TempDir() + "/cli_tpm_hard";
  fs::create_directories(dir);
  const CliRun data =
      run("tpm make-data --split dev_hard --skip 1 --houses 1 --steps 40 --every 6 "
          "--cell-size 0.6 --out " +
          dir + "/hard.bin");
  ASSERT_EQ(data.status, 0) << data.err;
  EXPECT_NE(data.out.find("in 1 dev_hard houses"), std::string::npos) << data.out;
  // The same walk with the VLM's word on each label: the geometry channels are the same, and
  // every label cell holds CMap_multi times a mean score, so never more and somewhere less.
  ASSERT_EQ(run("tpm make-data --split dev_hard --skip 1 --houses 1 --steps 40 --every 6 "
                "--cell-size 0.6 --vlm-checked --out " +
                dir + "/checked.bin")
                .status,
            0);
  {
    const auto input = sonar::prediction::readSampleInput(dir + "/hard.bin");
    const auto plain = sonar::prediction::readSamples(dir + "/hard.bin", input);
    const auto checked = sonar::prediction::readSamples(dir + "/checked.bin", input);
    ASSERT_EQ(plain.size(), checked.size());
    ASSERT_FALSE(plain.empty());
    const std::size_t plane = static_cast<std::size_t>(input.crop_cells) * input.crop_cells;
    std::size_t lower = 0;
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const auto& a = plain[i].input.data;
      const auto& b = checked[i].input.data;
      ASSERT_EQ(a.size(), b.size());
      for (std::size_t k = 0; k < a.size(); ++k) {
        const std::size_t channel = k / plane;
        const bool label = channel >= 2 && channel + 1 < a.size() / plane;
        if (!label) {
          ASSERT_EQ(a[k], b[k]) << "snapshot " << i << " channel " << channel;
          continue;
        }
        ASSERT_LE(b[k], a[k]) << "snapshot " << i << " channel " << channel;
        lower += b[k] < a[k];
      }
    }
    EXPECT_GT(lower, 0u);
    // The same walk with the clean detector: the same geometry, other labels.
    ASSERT_EQ(run("tpm make-data --split dev_hard --skip 1 --houses 1 --steps 40 --every 6 "
                  "--cell-size 0.6 --detector clean --out " +
                  dir + "/clean.bin")
                  .status,
              0);
    const auto clean = sonar::prediction::readSamples(dir + "/clean.bin", input);
    ASSERT_EQ(clean.size(), plain.size());
    std::size_t differ = 0;
    for (std::size_t i = 0; i < plain.size(); ++i) {
      const auto& a = plain[i].input.data;
      const auto& b = clean[i].input.data;
      ASSERT_TRUE(std::equal(a.begin(), a.begin() + 2 * plane, b.begin()));
      differ += !std::equal(a.begin() + 2 * plane, a.end(), b.begin() + 2 * plane);
    }
    EXPECT_GT(differ, 0u);
  }
  const CliRun train = run("tpm train --data " + dir + "/hard.bin --val " + dir +
                           "/hard.bin --epochs 1 --out " + dir + "/model");
  ASSERT_EQ(train.status, 0) << train.err;
  std::ifstream manifest(dir + "/model/manifest.json");
  const auto m = nlohmann::json::parse(manifest);
  EXPECT_DOUBLE_EQ(m["input"]["cell_size_m"].get<double>(), 0.6);
  EXPECT_EQ(m["input"]["crop_cells"], 64);
  const CliRun ev =
      run("tpm evaluate --data " + dir + "/hard.bin --checkpoint " + dir + "/model/tpm.pt");
  EXPECT_EQ(ev.status, 0) << ev.err;
  // Files of two encodings do not mix; nor is a split's whole house list skipped.
  ASSERT_EQ(
      run("tpm make-data --split val --houses 1 --steps 20 --every 6 --out " + dir + "/easy.bin")
          .status,
      0);
  const CliRun mixed = run("tpm train --data " + dir + "/hard.bin " + dir + "/easy.bin --val " +
                           dir + "/hard.bin --epochs 1 --out " + dir + "/mixed");
  EXPECT_EQ(mixed.status, 2);
  EXPECT_EQ(lines(mixed.err), 1) << mixed.err;
  EXPECT_NE(mixed.err.find("easy.bin"), std::string::npos) << mixed.err;
  // The walks of a shard: the two shards of three val houses' walks hold them all between them.
  std::size_t sharded = 0;
  for (const char* k : {"1/2", "2/2"}) {
    const CliRun part =
        run(std::string("tpm make-data --split val --houses 3 --steps 20 --every 6 --shard ") + k +
            " --out " + dir + "/part.bin");
    ASSERT_EQ(part.status, 0) << part.err;
    sharded += std::stoul(part.out.substr(part.out.find("snapshots from ") + 15));
  }
  EXPECT_EQ(sharded, 3u);
  const CliRun preset =
      run("tpm make-data --split val --houses 1 --steps 20 --detector cleann --out " + dir +
          "/none.bin");
  EXPECT_EQ(preset.status, 2);
  EXPECT_NE(preset.err.find("--detector"), std::string::npos) << preset.err;
  const CliRun skip = run("tpm make-data --split dev_hard --skip 11 --out " + dir + "/none.bin");
  EXPECT_EQ(skip.status, 2);
  EXPECT_NE(skip.err.find("--skip"), std::string::npos) << skip.err;
  EXPECT_FALSE(fs::exists(dir + "/none.bin"));
}

TEST(Cli, SonarAgentOptionsAreCheckedBeforeRunning) {
  const std::string dir = ::testing::TempDir() + "/cli_agent_bad";
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  const std::string ds = dir + "/val_mini.json.gz";
  const CliRun a =
      run("eval --dataset " + ds + " --agent sonar --disable STL,XYZ --out " + dir + "/o");
  EXPECT_EQ(a.status, 2);
  EXPECT_EQ(lines(a.err), 1) << a.err;
  EXPECT_NE(a.err.find("XYZ"), std::string::npos) << a.err;
  const CliRun b =
      run("eval --dataset " + ds + " --agent frontier --disable TPM --out " + dir + "/o");
  EXPECT_EQ(b.status, 2);
  EXPECT_EQ(lines(b.err), 1) << b.err;
  // FLOORS is the one switch the baselines have too.
  const CliRun floors = run("eval --dataset " + ds +
                            " --agent frontier --disable FLOORS --episodes 1 --max-steps 3 "
                            "--no-progress --out " +
                            dir + "/one_floor");
  EXPECT_EQ(floors.status, 0) << floors.err;
  std::ofstream(dir + "/bad.pt") << "not a checkpoint";
  const CliRun c =
      run("eval --dataset " + ds + " --agent sonar --tpm " + dir + "/bad.pt --out " + dir + "/o");
  EXPECT_EQ(c.status, 2);
  EXPECT_EQ(lines(c.err), 1) << c.err;
  EXPECT_NE(c.err.find("bad.pt"), std::string::npos) << c.err;
  // A bad setting: exit 2, one line naming the file and the key, and no output folder.
  auto rejects = [&](const std::string& name, const std::string& yaml, const std::string& error) {
    std::ofstream(dir + "/" + name + ".yaml") << yaml;
    const CliRun r = run("eval --dataset " + ds + " --agent sonar --config " + dir + "/" + name +
                         ".yaml --out " + dir + "/" + name);
    EXPECT_EQ(r.status, 2);
    EXPECT_EQ(r.err, "sonar: " + dir + "/" + name + ".yaml: " + error + "\n");
    EXPECT_FALSE(fs::exists(dir + "/" + name));
  };
  rejects("bad", "dar:\n  epsilonn: 1\n", "dar.epsilonn: unknown setting");
  rejects("window", "sci_window_steps: 0\n", "sci_window_steps: must be at least 1 (frames)");
  rejects("gate", "map:\n  vlm_check_min_score: 1.5\n",
          "map.vlm_check_min_score: expected a score in [0, 1)");
  rejects("standoff", "standoff_view_m: -1\n",
          "standoff_view_m: must be 0 (off) or a distance in metres");
  rejects("vlm_reject", "vlm_reject_radius_m: -0.5\n",
          "vlm_reject_radius_m: must be 0 (reject_radius_m) or a distance in metres");
  rejects("look_every", "look_around_every_m: -3\n",
          "look_around_every_m: must be 0 (off) or a distance in metres");
  rejects("look_unseen", "look_around_every_m: 3\nlook_around_min_unseen_m2: -1\n",
          "look_around_min_unseen_m2: must be 0 (the whole turn) or an area in square metres");
  rejects("look_range", "look_around_range_m: 0\n",
          "look_around_range_m: must be a distance in metres above 0");
  // A YAML error that quotes a line break (found by config_fuzzer) still gives one line.
  const CliRun e2 =
      run("eval --dataset " + ds + " --agent sonar --config " + std::string(SONAR_SOURCE_DIR) +
          "/fuzz/corpus/config/crash-bad-escape.yaml --out " + dir + "/o");
  EXPECT_EQ(e2.status, 2);
  EXPECT_EQ(lines(e2.err), 1) << e2.err;
  EXPECT_NE(e2.err.find("crash-bad-escape.yaml: not valid YAML"), std::string::npos) << e2.err;
  // The shipped configs/sonar.yaml is a valid file of the defaults.
  const CliRun f = run("eval --dataset " + ds +
                       " --agent sonar --episodes 1 --max-steps 5 "
                       "--no-progress --config " +
                       std::string(SONAR_SOURCE_DIR) + "/configs/sonar.yaml --out " + dir + "/cfg");
  EXPECT_EQ(f.status, 0) << f.err;
  std::ifstream summary(dir + "/cfg/summary.json");
  const auto recorded = nlohmann::json::parse(summary)["agent_config"];
  EXPECT_DOUBLE_EQ(recorded["dar"]["epsilon"].get<double>(), 0.5);
  // The TPM checkpoint a run used is recorded with it; the frontier baseline uses none.
  EXPECT_EQ(recorded.value("tpm_checkpoint", ""),
            std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt");
  EXPECT_EQ(recorded.value("tpm_checkpoint_fnv1a", "").size(), 16u);
  EXPECT_EQ(recorded.value("detector", ""), "default");
  // Resuming that folder with another agent config is refused, and the folder is left as it was.
  const std::string before = fileText(dir + "/cfg/summary.json");
  const CliRun g = run("eval --dataset " + ds +
                       " --agent sonar --episodes 1 --max-steps 5 "
                       "--no-progress --disable VM --resume --out " +
                       dir + "/cfg");
  EXPECT_EQ(g.status, 2);
  EXPECT_EQ(g.err, "sonar: " + dir +
                       "/cfg/run.json: agent_config.components_disabled: the "
                       "finished episodes here were run with other settings; use a new --out or "
                       "run without --resume\n");
  EXPECT_EQ(fileText(dir + "/cfg/summary.json"), before);
  EXPECT_EQ(countLines(dir + "/cfg/episodes.jsonl"), 1u);
  ASSERT_EQ(run("eval --dataset " + ds +
                " --agent frontier --episodes 1 --max-steps 5 "
                "--no-progress --out " +
                dir + "/fr")
                .status,
            0);
  std::ifstream frontier_summary(dir + "/fr/summary.json");
  const nlohmann::json frontier_config = nlohmann::json::parse(frontier_summary)["agent_config"];
  EXPECT_FALSE(frontier_config.contains("tpm_checkpoint"));
  EXPECT_FALSE(frontier_config.contains("targeting"));  // recorded only for fbe
  ASSERT_EQ(run("eval --dataset " + ds +
                " --agent fbe --episodes 1 --max-steps 5 --no-progress --out " + dir + "/fbe")
                .status,
            0);
  std::ifstream fbe_summary(dir + "/fbe/summary.json");
  const nlohmann::json fbe = nlohmann::json::parse(fbe_summary);
  EXPECT_EQ(fbe["agent_config"]["targeting"], "first_detection");
  EXPECT_EQ(fbe["agent_config"]["exploration"], "nearest_frontier");
  EXPECT_FALSE(fbe["agent_config"].contains("tpm_checkpoint"));
  EXPECT_EQ(
      run("eval --dataset " + ds + " --agent fbe --disable TPM --out " + dir + "/fbe2").status, 2);
  const CliRun d = run("ablate --dataset " + ds + " --rows full,nonsense --out " + dir + "/t");
  EXPECT_EQ(d.status, 2);
  EXPECT_NE(d.err.find("nonsense"), std::string::npos) << d.err;
  EXPECT_FALSE(fs::exists(dir + "/o/summary.json"));
  EXPECT_FALSE(fs::exists(dir + "/t/table.json"));
}

TEST(Cli, ShardsMergeIntoWhatTheSingleRunWrites) {
  const std::string dir = ::testing::TempDir() + "/cli_shards";
  fs::remove_all(dir);
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  const std::string ds = dir + "/val_mini.json.gz";
  const std::string common =
      "eval --dataset " + ds + " --agent frontier --episodes 9 --max-steps 30 --no-progress";
  ASSERT_EQ(run(common + " --jobs 1 --out " + dir + "/single").status, 0);
  std::size_t total = 0;
  for (int k = 1; k <= 3; ++k) {
    const std::string out = dir + "/s" + std::to_string(k);
    ASSERT_EQ(run(common + " --jobs 2 --shard " + std::to_string(k) + "/3 --out " + out).status, 0);
    total += countLines(out + "/episodes.jsonl");
  }
  EXPECT_EQ(total, 9u);  // a partition: every episode in exactly one shard
  const std::string shards = dir + "/s1 " + dir + "/s2 " + dir + "/s3";
  const CliRun m = run("merge " + shards + " --out " + dir + "/merged");
  ASSERT_EQ(m.status, 0) << m.err;
  for (const char* f : {"episodes.jsonl", "summary.json", "summary.md", "run.json"})
    EXPECT_EQ(fileText(dir + "/merged/" + f), fileText(dir + "/single/" + f)) << f;

  // A missing shard is named; nothing is written.
  const CliRun missing = run("merge " + dir + "/s1 " + dir + "/s3 --out " + dir + "/partial");
  EXPECT_EQ(missing.status, 2);
  EXPECT_EQ(lines(missing.err), 1) << missing.err;
  EXPECT_NE(missing.err.find("missing shard 2/3"), std::string::npos) << missing.err;
  EXPECT_FALSE(fs::exists(dir + "/partial"));
  // A shard of another run (another agent) is refused, and so is a shard given twice.
  ASSERT_EQ(run("eval --dataset " + ds +
                " --agent random --episodes 9 --max-steps 30 --no-progress --shard 2/3 --out " +
                dir + "/other")
                .status,
            0);
  const CliRun other =
      run("merge " + dir + "/s1 " + dir + "/other " + dir + "/s3 --out " + dir + "/x");
  EXPECT_EQ(other.status, 2);
  EXPECT_NE(other.err.find("not a shard of the same run"), std::string::npos) << other.err;
  EXPECT_EQ(run("merge " + shards + " " + dir + "/s2 --out " + dir + "/x").status, 2);
  EXPECT_EQ(run("merge " + dir + "/single --out " + dir + "/x").status, 2);  // not a shard
  EXPECT_FALSE(fs::exists(dir + "/x"));

  // An unfinished episode is listed by id; --allow-partial writes the rest; --resume finishes
  // the shard and the merge is the single run again.
  const std::string s2 = dir + "/s2/episodes.jsonl";
  const std::string full = fileText(s2);
  const std::string first_line = full.substr(0, full.find('\n') + 1);
  const std::string cut_id = nlohmann::json::parse(first_line)["episode_id"];
  sonar::core::writeFileAtomic(s2, full.substr(first_line.size()));
  const CliRun unfinished = run("merge " + shards + " --out " + dir + "/partial");
  EXPECT_EQ(unfinished.status, 2);
  EXPECT_NE(unfinished.err.find(cut_id), std::string::npos) << unfinished.err;
  const CliRun partial = run("merge " + shards + " --allow-partial --out " + dir + "/partial");
  ASSERT_EQ(partial.status, 0) << partial.err;
  std::ifstream ps(dir + "/partial/summary.json");
  const auto psum = nlohmann::json::parse(ps);
  EXPECT_FALSE(psum["complete"].get<bool>());
  EXPECT_EQ(psum["episodes"], 8);
  ASSERT_EQ(run(common + " --shard 2/3 --resume --out " + dir + "/s2").status, 0);
  ASSERT_EQ(run("merge " + shards + " --out " + dir + "/merged2").status, 0);
  EXPECT_EQ(fileText(dir + "/merged2/summary.json"), fileText(dir + "/single/summary.json"));
  EXPECT_EQ(run(common + " --shard 2/3 --resume --out " + dir + "/s1").status, 2);  // 1/3's
  EXPECT_EQ(run(common + " --shard 4/3 --out " + dir + "/y").status, 2);

  // Ablate shards merge row by row into the single ablate's folders and table.
  const std::string ab = "ablate --dataset " + ds +
                         " --rows frontier,random --episodes 6 --max-steps 30 --no-progress";
  ASSERT_EQ(run(ab + " --out " + dir + "/ab").status, 0);
  ASSERT_EQ(run(ab + " --shard 1/2 --out " + dir + "/ab1").status, 0);
  EXPECT_EQ(run("merge " + dir + "/ab1 --out " + dir + "/abm").status, 2);  // 2/2 missing
  EXPECT_FALSE(fs::exists(dir + "/abm"));
  ASSERT_EQ(run(ab + " --shard 2/2 --out " + dir + "/ab2").status, 0);
  const CliRun abm = run("merge " + dir + "/ab1 " + dir + "/ab2 --out " + dir + "/abm");
  ASSERT_EQ(abm.status, 0) << abm.err;
  for (const char* f : {"table.json", "table.md", "frontier/episodes.jsonl", "random/summary.json"})
    EXPECT_EQ(fileText(dir + "/abm/" + f), fileText(dir + "/ab/" + f)) << f;
}

TEST(Cli, MpiRanksGiveWhatOneWorkerGives) {
  // Open MPI is one of the README's packages: mpirun must be there.
  ASSERT_EQ(std::system("command -v mpirun > /dev/null"), 0) << "mpirun not found (openmpi-bin)";
  const std::string dir = ::testing::TempDir() + "/cli_mpi";
  fs::remove_all(dir);
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  const std::string args = "eval --dataset " + dir +
                           "/val_mini.json.gz --agent frontier --episodes 20 --max-steps 80 "
                           "--no-progress";
  ASSERT_EQ(run(args + " --jobs 1 --out " + dir + "/single").status, 0);
  const std::string mpirun =
      "mpirun --allow-run-as-root --oversubscribe -np 2 " + std::string(SONAR_BINARY) + " " + args +
      " --mpi --mpi-block 3 --out " + dir + "/mpi > " + dir + "/mpi.out 2> " + dir + "/mpi.log";
  ASSERT_EQ(std::system(mpirun.c_str()), 0) << fileText(dir + "/mpi.log");
  for (const char* f : {"episodes.jsonl", "summary.json", "run.json"})
    EXPECT_EQ(fileText(dir + "/mpi/" + f), fileText(dir + "/single/" + f)) << f;
  // Rank 1 ran some of them and said how long its MPI calls took (on stderr, apart from rank
  // 0's summary on stdout, which mpirun may interleave with it).
  EXPECT_NE(fileText(dir + "/mpi.log").find("mpi rank 1: "), std::string::npos)
      << fileText(dir + "/mpi.log");
}

TEST(Cli, SlurmArrayScriptRunsItsShardAndSubmitsTheMerge) {
  // scripts/slurm/eval_array.sbatch as Slurm would run tasks 1 and 2 of a 2-task array, with an
  // sbatch stand-in that records the merge job instead of submitting it.
  const std::string dir = ::testing::TempDir() + "/cli_slurm";
  fs::remove_all(dir);
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  fs::create_directories(dir + "/bin");
  {
    std::ofstream stub(dir + "/bin/sbatch");
    stub << "#!/bin/sh\nprintf '%s\\n' \"$@\" > " << dir << "/sbatch_args\n";
  }
  fs::permissions(dir + "/bin/sbatch", fs::perms::owner_all);
  const std::string script = std::string(SONAR_SOURCE_DIR) + "/scripts/slurm/eval_array.sbatch";
  const std::string ds = dir + "/val_mini.json.gz";
  for (int k = 1; k <= 2; ++k) {
    const std::string cmd =
        "PATH=" + dir + "/bin:$PATH SONAR=" + std::string(SONAR_BINARY) +
        " SLURM_ARRAY_TASK_ID=" + std::to_string(k) +
        " SLURM_ARRAY_TASK_COUNT=2 SLURM_ARRAY_JOB_ID=77 SLURM_CPUS_PER_TASK=1 bash " + script +
        " " + ds + " frontier " + dir + "/out --episodes 6 --max-steps 20 > " + dir +
        "/task.log 2>&1";
    ASSERT_EQ(std::system(cmd.c_str()), 0) << fileText(dir + "/task.log");
    EXPECT_TRUE(fs::exists(dir + "/out/shard_" + std::to_string(k) + "/episodes.jsonl"));
  }
  // The last task submitted the merge, dependent on the whole array.
  const std::string args = fileText(dir + "/sbatch_args");
  EXPECT_NE(args.find("--dependency=afterok:77"), std::string::npos) << args;
  const std::string wrap = args.substr(args.find("--wrap=") + 7);
  ASSERT_EQ(std::system(wrap.c_str()), 0) << wrap;
  ASSERT_EQ(
      run("eval --dataset " + ds +
          " --agent frontier --episodes 6 --max-steps 20 --no-progress --out " + dir + "/single")
          .status,
      0);
  EXPECT_EQ(fileText(dir + "/out/merged/episodes.jsonl"), fileText(dir + "/single/episodes.jsonl"));
  EXPECT_EQ(fileText(dir + "/out/merged/summary.json"), fileText(dir + "/single/summary.json"));
}

TEST(Cli, AblateWritesTheTableWithIntervalsAndPairedDifferences) {
  const std::string dir = ::testing::TempDir() + "/cli_ablate";
  ASSERT_EQ(run("dataset make --split val_mini --out " + dir).status, 0);
  const std::string out = dir + "/table";
  fs::remove_all(out);
  const CliRun r = run("ablate --dataset " + dir +
                       "/val_mini.json.gz --episodes 2 --max-steps 150 --jobs 2 --no-progress "
                       "--rows STL+TPM,full,frontier,oracle --out " +
                       out);
  ASSERT_EQ(r.status, 0) << r.err;
  std::ifstream in(out + "/table.json");
  const auto t = nlohmann::json::parse(in);
  ASSERT_EQ(t["rows"].size(), 4u);
  std::map<std::string, nlohmann::json> rows;
  for (const auto& row : t["rows"]) {
    for (const char* k : {"name", "disabled", "agent", "episodes", "success", "spl", "soft_spl",
                          "dts", "success_ci", "spl_ci"}) {
      EXPECT_TRUE(row.contains(k)) << k;
    }
    EXPECT_EQ(row["episodes"], 2);
    rows[row["name"]] = row;
  }
  EXPECT_EQ(rows["STL+TPM"]["disabled"], nlohmann::json({"MOL", "VM"}));
  EXPECT_EQ(rows["full"]["disabled"], nlohmann::json::array());
  EXPECT_EQ(rows["frontier"]["agent"], "frontier");
  EXPECT_DOUBLE_EQ(rows["full"]["delta_success_vs_full"]["mean"].get<double>(), 0.0);
  EXPECT_DOUBLE_EQ(rows["oracle"]["success"].get<double>(), 1.0);
  const auto sci = rows["full"]["success_ci"];
  EXPECT_LE(sci[0].get<double>(), rows["full"]["success"].get<double>());
  EXPECT_GE(sci[1].get<double>(), rows["full"]["success"].get<double>());
  ASSERT_TRUE(fs::exists(out + "/table.md"));
  // The table's failure anatomy is each row's summary.json anatomy, in percent.
  const std::string md = fileText(out + "/table.md");
  EXPECT_NE(md.find("| row | timeout | false-positive STOP | STOP short of the goal | stuck |"),
            std::string::npos);
  const nlohmann::json oracle_anatomy = rows["oracle"]["failure_anatomy"];
  EXPECT_DOUBLE_EQ(oracle_anatomy["timeout"].get<double>(), 0.0);
  EXPECT_NE(md.find("| oracle | 0.0 | 0.0 | 0.0 | 0.0 |"), std::string::npos) << md;
  EXPECT_TRUE(fs::exists(out + "/full/episodes.jsonl"));
  // The sonar rows record what the agent did.
  std::ifstream ep(out + "/full/episodes.jsonl");
  std::string line;
  ASSERT_TRUE(std::getline(ep, line));
  EXPECT_TRUE(nlohmann::json::parse(line)["agent_info"].contains("stop_reason"));

  // `sonar compare` pairs two of the rows and agrees with the table's paired differences.
  const std::string cmp_path = dir + "/frontier_vs_full.json";
  const CliRun c =
      run("compare " + out + "/frontier " + out + "/full/episodes.jsonl --out " + cmp_path);
  ASSERT_EQ(c.status, 0) << c.err;
  EXPECT_NE(c.out.find("ΔSR a − b"), std::string::npos) << c.out;
  std::ifstream cmp_in(cmp_path);
  const auto cmp = nlohmann::json::parse(cmp_in);
  EXPECT_EQ(cmp["episodes"], 2);
  EXPECT_DOUBLE_EQ(cmp["delta_success"]["mean"].get<double>(),
                   rows["frontier"]["delta_success_vs_full"]["mean"].get<double>());
  EXPECT_DOUBLE_EQ(cmp["delta_spl"]["mean"].get<double>(),
                   rows["frontier"]["delta_spl_vs_full"]["mean"].get<double>());
  EXPECT_DOUBLE_EQ(cmp["a_summary"]["spl"].get<double>(), rows["frontier"]["spl"].get<double>());

  // A malformed episodes.jsonl: one line naming the file and line, exit 2, no --out written.
  const std::string bad = dir + "/bad_episodes.jsonl";
  {
    std::ofstream b(bad);
    b << "{\"episode_id\": 3}\n";
  }
  fs::remove(cmp_path);
  const CliRun e = run("compare " + out + "/full " + bad + " --out " + cmp_path);
  EXPECT_EQ(e.status, 2);
  EXPECT_EQ(lines(e.err), 1) << e.err;
  EXPECT_EQ(e.err.rfind("sonar: " + bad + ": line 1: not an episode result", 0), 0u) << e.err;
  EXPECT_FALSE(fs::exists(cmp_path));
}

TEST(Cli, BenchStepReportsMedianAndP90) {
  const CliRun r = run("bench step --episodes 1 --max-steps 30");
  ASSERT_EQ(r.status, 0) << r.err;
  const auto j = nlohmann::json::parse(r.out);
  for (const char* k : {"step_ms_median", "step_ms_p90", "render_ms_median"}) {
    ASSERT_TRUE(j.contains(k)) << k;
    EXPECT_GT(j[k].get<double>(), 0.0) << k;
  }
  EXPECT_LE(j["step_ms_median"].get<double>(), j["step_ms_p90"].get<double>());
  EXPECT_GT(j["parts"]["mapping"]["median_ms"].get<double>(), 0.0);
}

TEST(Cli, DemoWritesAVideoATrajectoryAndAReportThatChromiumRendersCleanly) {
  const std::string dir = ::testing::TempDir() + "/cli_demo";
  fs::remove_all(dir);
  const CliRun r = run("demo --episodes 1 --out " + dir);
  ASSERT_EQ(r.status, 0) << r.err;
  for (const char* key : {"video:", "trajectory:", "summary:"}) {
    const auto at = r.out.find(key);
    ASSERT_NE(at, std::string::npos) << r.out;
    std::string path = r.out.substr(at + std::string(key).size());
    path = path.substr(0, path.find('\n'));
    path.erase(0, path.find_first_not_of(' '));
    EXPECT_TRUE(fs::exists(path)) << path;
    EXPECT_GT(fs::file_size(path), 1000u) << path;
  }
  const std::string check = std::string(SONAR_SOURCE_DIR) + "/scripts/check-report.sh ";
  EXPECT_EQ(std::system(
                (check + dir + "/run/summary.html " + dir + "/shot.png >" + dir + "/check.log 2>&1")
                    .c_str()),
            0);
  EXPECT_TRUE(fs::exists(dir + "/shot.png"));
  // The checker does fail: a console error and a broken link.
  std::ofstream(dir + "/bad.html") << "<!DOCTYPE html><html><body><img src=\"nothere.png\">"
                                      "<script>console.error('x')</script></body></html>";
  EXPECT_NE(std::system((check + dir + "/bad.html >/dev/null 2>&1").c_str()), 0);
}

}  // namespace

TEST(Cli, ProcthorHouseImportsPassesCheckAndGivesEpisodesTheOracleSolves) {
  const std::string dir = ::testing::TempDir() + "/cli_procthor";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string house =
      std::string(SONAR_SOURCE_DIR) + "/tests/data/procthor/procthor_train_1.json";
  const std::string scene = dir + "/procthor_train_1.json";
  const CliRun imp = run("scene import-procthor " + house + " --out " + scene);
  ASSERT_EQ(imp.status, 0) << imp.err;
  EXPECT_NE(imp.out.find("10 rooms"), std::string::npos) << imp.out;
  const CliRun check = run("scene check " + scene);
  EXPECT_EQ(check.status, 0) << check.out;
  const auto info = nlohmann::json::parse(run("scene info " + scene).out);
  EXPECT_EQ(info["rooms"],
            nlohmann::json({{"bathroom", 3}, {"bedroom", 3}, {"kitchen", 1}, {"living_room", 3}}));
  // Episodes for it (and a file that is not a scene: skipped with its reason, not fatal).
  std::ofstream(dir + "/broken.json") << "{\"format_version\": 1}";
  const CliRun ds =
      run("dataset make --scenes " + scene + " " + dir +
          "/broken.json --episodes-per-scene 60 --name procthor --out " + dir + "/ds");
  ASSERT_EQ(ds.status, 0) << ds.err;
  EXPECT_NE(ds.out.find(": 60 episodes in 1 houses"), std::string::npos) << ds.out;
  EXPECT_NE(ds.err.find("skipped " + dir + "/broken.json: "), std::string::npos) << ds.err;
  const CliRun ev = run("eval --dataset " + dir +
                        "/ds/procthor.json.gz --agent oracle --episodes 8"
                        " --jobs 2 --no-progress --out " +
                        dir + "/oracle");
  ASSERT_EQ(ev.status, 0) << ev.err;
  std::ifstream summary(dir + "/oracle/summary.json");
  EXPECT_DOUBLE_EQ(nlohmann::json::parse(summary)["success"].get<double>(), 1.0);
  // The SONAR agent runs in the imported house too (its `other` objects are seen, never
  // detected; they once crashed the simulated detector).
  const CliRun agent = run("eval --dataset " + dir +
                           "/ds/procthor.json.gz --agent sonar"
                           " --episodes 2 --max-steps 80 --jobs 2 --no-progress --out " +
                           dir + "/sonar");
  ASSERT_EQ(agent.status, 0) << agent.err;
  EXPECT_EQ(countLines(dir + "/sonar/episodes.jsonl"), 2u);
  EXPECT_EQ(run("dataset make --scenes " + scene + " --out " + dir + "/x").status, 2);
}

TEST(Cli, ProcthorImportRejectsMalformedHousesWithOneLine) {
  const std::string dir = ::testing::TempDir() + "/cli_procthor_bad";
  fs::remove_all(dir);
  fs::create_directories(dir);
  std::ifstream in(std::string(SONAR_SOURCE_DIR) + "/tests/data/procthor/procthor_train_1.json");
  const auto good = nlohmann::json::parse(in);
  auto write = [&](const std::string& name, const nlohmann::json& j) {
    std::ofstream(dir + "/" + name) << j.dump();
    return dir + "/" + name;
  };
  auto no_rooms = good;
  no_rooms.erase("rooms");
  auto unknown = good;
  unknown["objects"][1]["assetId"] = "Fridge_404";
  const std::string out = dir + "/scene.json";
  const CliRun r1 =
      run("scene import-procthor " + write("no_rooms.json", no_rooms) + " --out " + out);
  EXPECT_EQ(r1.status, 2);
  EXPECT_EQ(r1.err, "sonar: " + dir + "/no_rooms.json: rooms: missing field\n");
  const CliRun r2 =
      run("scene import-procthor " + write("unknown.json", unknown) + " --out " + out);
  EXPECT_EQ(r2.status, 2);
  EXPECT_EQ(lines(r2.err), 1) << r2.err;
  EXPECT_NE(r2.err.find("objects[1].assetId: unknown asset 'Fridge_404'"), std::string::npos);
  EXPECT_FALSE(fs::exists(out));  // nothing written
  const CliRun r3 = run("scene import-procthor " + dir + "/unknown.json --lenient --out " + out);
  EXPECT_EQ(r3.status, 0) << r3.err;
  EXPECT_NE(r3.err.find("warning: " + dir + "/unknown.json: objects[1].assetId"), std::string::npos)
      << r3.err;
  EXPECT_TRUE(fs::exists(out));
  // A coordinate far off (found by the procthor fuzzer: 3.4e24 m made the navigation grid's
  // cell count overflow an int) is refused by name.
  auto far = good;
  far["rooms"][0]["floorPolygon"][1]["z"] = 3.4e24;
  fs::remove(out);
  const CliRun r4 = run("scene import-procthor " + write("far.json", far) + " --out " + out);
  EXPECT_EQ(r4.status, 2);
  EXPECT_EQ(r4.err, "sonar: " + dir +
                        "/far.json: rooms[0].floorPolygon[1].z: expected a coordinate within 200 m "
                        "of the origin\n");
  EXPECT_FALSE(fs::exists(out));

  // A split file (gzipped JSON lines): --index picks a house, --all imports the good ones.
  const std::string split = dir + "/train.jsonl.gz";
  {
    const std::string text = good.dump() + "\n" + no_rooms.dump() + "\n" + good.dump() + "\n";
    std::ofstream(split, std::ios::binary) << sonar::core::gzipCompress(text);
  }
  const CliRun one = run("scene import-procthor " + split + " --index 2 --out " + dir + "/h2.json");
  EXPECT_EQ(one.status, 0) << one.err;
  EXPECT_NE(one.out.find("wrote " + dir + "/h2.json"), std::string::npos);
  EXPECT_EQ(run("scene import-procthor " + split + " --out " + dir + "/h.json").status, 2);
  EXPECT_EQ(run("scene import-procthor " + split + " --index 7 --out " + dir + "/h.json").status,
            2);
  const CliRun all = run("scene import-procthor " + split + " --all --out " + dir + "/all");
  EXPECT_EQ(all.status, 0) << all.err;
  EXPECT_TRUE(fs::exists(dir + "/all/train_0.json"));
  EXPECT_FALSE(fs::exists(dir + "/all/train_1.json"));
  EXPECT_TRUE(fs::exists(dir + "/all/train_2.json"));
  EXPECT_NE(all.err.find("skipped: " + split + ":2: rooms: missing field"), std::string::npos)
      << all.err;
}
