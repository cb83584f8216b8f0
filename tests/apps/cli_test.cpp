// End-to-end tests of the sonar CLI: exit codes, one-line errors, files written or not.

#include <gtest/gtest.h>

#include <sys/wait.h>
#include <array>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <sstream>

namespace {

namespace fs = std::filesystem;

struct CliRun {
  int status = -1;
  std::string out;
  std::string err;
};

CliRun run(const std::string& args) {
  const std::string dir = ::testing::TempDir();
  // ctest runs test cases in parallel: each call gets its own stderr file.
  static int calls = 0;
  const auto* info = ::testing::UnitTest::GetInstance()->current_test_info();
  const std::string err_path =
      dir + "/stderr_" + info->name() + "_" + std::to_string(++calls) + ".txt";
  const std::string cmd = std::string(SONAR_BINARY) + " " + args + " 2>" + err_path;
  CliRun r;
  FILE* pipe = popen(cmd.c_str(), "r");
  std::array<char, 4096> buf{};
  std::size_t n;
  while ((n = fread(buf.data(), 1, buf.size(), pipe)) > 0) r.out.append(buf.data(), n);
  const int raw = pclose(pipe);
  r.status = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
  std::ifstream in(err_path);
  std::stringstream ss;
  ss << in.rdbuf();
  r.err = ss.str();
  return r;
}

int lines(const std::string& s) {
  int n = 0;
  for (char c : s) n += c == '\n';
  return n;
}

TEST(Cli, UnknownFlagExitsTwoWithOneLine) {
  const CliRun r = run("scene generate --seed 1 --out /tmp/x.json --colour blue");
  EXPECT_EQ(r.status, 2);
  EXPECT_EQ(lines(r.err), 1) << r.err;
  EXPECT_NE(r.err.find("--colour"), std::string::npos) << r.err;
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
    EXPECT_EQ(r.err, "sonar: " + bad + ": objects[3].size: expected 3 positive numbers\n") << cmd;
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
}

}  // namespace
