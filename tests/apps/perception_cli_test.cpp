// End-to-end tests of HTTP perception: `sonar eval --perception` against `sonar serve-perception`
// child processes (docs/perception-protocol.md).

#include <gtest/gtest.h>

#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <regex>
#include <string>
#include <thread>
#include <vector>

#include "apps/cli_run.hpp"

namespace {

namespace fs = std::filesystem;
using namespace sonar::test;  // run, CliRun, lines, countLines

/// A child process running `sonar ARGS`; its stdout goes to a pipe (read with firstLine()).
class Child {
 public:
  explicit Child(const std::vector<std::string>& args) {
    int fds[2];
    if (pipe(fds) != 0) throw std::runtime_error("pipe failed");
    pid_ = fork();
    if (pid_ == 0) {
      dup2(fds[1], STDOUT_FILENO);
      close(fds[0]);
      close(fds[1]);
      std::vector<char*> argv{const_cast<char*>(SONAR_BINARY)};
      for (const auto& a : args) argv.push_back(const_cast<char*>(a.c_str()));
      argv.push_back(nullptr);
      execv(SONAR_BINARY, argv.data());
      _exit(127);
    }
    close(fds[1]);
    out_ = fdopen(fds[0], "r");
  }
  ~Child() {
    kill();
    if (out_) fclose(out_);
  }
  /// The first line the child prints (blocks until it does or exits).
  std::string firstLine() {
    char buf[512] = {0};
    return fgets(buf, sizeof(buf), out_) ? std::string(buf) : std::string();
  }
  void kill() {
    if (pid_ <= 0) return;
    ::kill(pid_, SIGKILL);
    waitpid(pid_, nullptr, 0);
    pid_ = -1;
  }
  /// Waits for the child to exit; its exit status, or -1.
  int wait() {
    if (pid_ <= 0) return status_;
    int raw = 0;
    waitpid(pid_, &raw, 0);
    pid_ = -1;
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return status_;
  }
  /// Whether the child is still running (reaps it when it has exited).
  bool running() {
    int raw = 0;
    if (pid_ <= 0 || waitpid(pid_, &raw, WNOHANG) == 0) return pid_ > 0;
    pid_ = -1;
    status_ = WIFEXITED(raw) ? WEXITSTATUS(raw) : -1;
    return false;
  }

 private:
  pid_t pid_ = -1;
  int status_ = -1;
  FILE* out_ = nullptr;
};

/// `sonar serve-perception` on `port` (0: a free one); port() is the one it bound.
class PerceptionServer {
 public:
  explicit PerceptionServer(int port = 0)
      : child_({"serve-perception", "--port", std::to_string(port)}) {
    const std::string line = child_.firstLine();
    std::smatch m;
    if (std::regex_search(line, m, std::regex(R"(http://127\.0\.0\.1:([0-9]+))")))
      port_ = std::stoi(m[1]);
  }
  int port() const { return port_; }
  std::string url() const { return "http://127.0.0.1:" + std::to_string(port_); }
  void kill() { child_.kill(); }

 private:
  Child child_;
  int port_ = 0;
};

/// Episode id → the episode's line of episodes.jsonl.
std::map<std::string, nlohmann::json> episodes(const std::string& dir) {
  std::map<std::string, nlohmann::json> out;
  std::ifstream in(dir + "/episodes.jsonl");
  for (std::string line; std::getline(in, line);) {
    const auto j = nlohmann::json::parse(line);
    out[j["episode_id"]] = j;
  }
  return out;
}

/// The val_mini episodes, made in `dir` (each test its own: ctest runs them in parallel).
std::string valMini(const std::string& dir) {
  EXPECT_EQ(run("dataset make --split val_mini --out " + dir + "/dataset").status, 0);
  return dir + "/dataset/val_mini.json.gz";
}

TEST(PerceptionCli, HttpPerceptionGivesTheSameEpisodesAsInProcess) {
  PerceptionServer server;
  ASSERT_GT(server.port(), 0);
  const std::string dir = ::testing::TempDir() + "/perception_cli_same";
  fs::remove_all(dir);
  // 20 episodes; the step limit keeps the test near a minute on two loaded cores (the full
  // 500-step comparison is in docs/real-models.md).
  const std::string common = "eval --dataset " + valMini(dir) +
                             " --episodes 20 --max-steps 60 --seed 11 --jobs 2 --no-progress";
  const CliRun local = run(common + " --out " + dir + "/local");
  ASSERT_EQ(local.status, 0) << local.err;
  const CliRun remote = run(common + " --perception " + server.url() + " --out " + dir + "/http");
  ASSERT_EQ(remote.status, 0) << remote.err;
  const auto a = episodes(dir + "/local"), b = episodes(dir + "/http");
  ASSERT_EQ(a.size(), 20u);
  ASSERT_EQ(b.size(), 20u);
  int steps = 0;
  for (const auto& [id, episode] : a) {
    ASSERT_TRUE(b.count(id)) << id;
    EXPECT_EQ(episode.dump(), b.at(id).dump()) << id;  // every field, bit for bit
    EXPECT_EQ(b.at(id)["agent_info"]["perception_failures"], 0) << id;
    steps += episode["steps"].get<int>();
  }
  EXPECT_GT(steps, 20 * 30);  // the episodes really ran perception
}

TEST(PerceptionCli, KillingTheServerMidRunLosesNoEpisodeAndARestartIsUsedAgain) {
  const std::string dir = ::testing::TempDir() + "/perception_cli_kill";
  fs::remove_all(dir);
  fs::create_directories(dir);
  const std::string config = dir + "/perception.yaml";
  std::ofstream(config) << "detector: {timeout_ms: 2000, retries: 1, backoff_ms: 10, "
                           "retry_after_s: 0.5}\n"
                           "vlm: {timeout_ms: 2000, retries: 1, backoff_ms: 10, "
                           "retry_after_s: 0.5}\n";
  auto server = std::make_unique<PerceptionServer>();
  const int port = server->port();
  ASSERT_GT(port, 0);
  const std::string out = dir + "/run";
  Child eval({"eval", "--dataset", valMini(dir), "--episodes", "6", "--max-steps", "40", "--seed",
              "5", "--jobs", "1", "--no-progress", "--perception", server->url(),
              "--perception-config", config, "--out", out});
  auto waitForLines = [&](std::size_t n) {
    for (int i = 0; i < 6000 && eval.running() && countLines(out + "/episodes.jsonl") < n; ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(20));
  };
  waitForLines(1);
  server->kill();
  const std::size_t killed_at = countLines(out + "/episodes.jsonl");
  waitForLines(killed_at + 2);  // two more episodes run with the service dead
  server = std::make_unique<PerceptionServer>(port);
  ASSERT_EQ(server->port(), port);
  const std::size_t restarted_at = countLines(out + "/episodes.jsonl");
  EXPECT_LT(restarted_at, 5u) << "the run finished before the restart could be tested";
  ASSERT_EQ(eval.wait(), 0);

  std::ifstream in(out + "/episodes.jsonl");
  std::vector<int> failures;
  for (std::string line; std::getline(in, line);)
    failures.push_back(nlohmann::json::parse(line)["agent_info"]["perception_failures"]);
  std::printf("killed after %zu episodes, restarted after %zu; perception_failures:", killed_at,
              restarted_at);
  for (const int f : failures) std::printf(" %d", f);
  std::printf("\n");
  ASSERT_EQ(failures.size(), 6u);  // every episode recorded
  EXPECT_EQ(failures.front(), 0);  // before the kill
  int total = 0;
  for (std::size_t i = killed_at; i < restarted_at; ++i) total += failures[i];
  EXPECT_GT(total, 0) << "episodes run while the server was dead count their failures";
  for (std::size_t i = restarted_at + 1; i < failures.size(); ++i)
    EXPECT_EQ(failures[i], 0) << "episode " << i << " started after the restart";
  const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
  EXPECT_EQ(summary["episodes"], 6);
}

TEST(PerceptionCli, BadUrlsAndConfigsExitTwoWithOneLineAndTheShippedConfigsLoad) {
  const std::string dir = ::testing::TempDir() + "/perception_cli_bad";
  fs::create_directories(dir);
  const std::string ds = valMini(dir);
  const std::string eval = "eval --dataset " + ds + " --episodes 1 --out " + dir + "/o ";
  const CliRun url = run(eval + "--perception ftp://gpu:21");
  EXPECT_EQ(url.status, 2);
  EXPECT_EQ(url.err, "sonar: --perception: expected http://HOST:PORT[/PATH], got 'ftp://gpu:21'\n");
  const std::map<std::string, std::string> bad = {
      {"detector: {urll: http://x:1}\n", "detector.urll: unknown setting"},
      {"vlm: {url: http://x:1, timeout_ms: fast}\n", "vlm.timeout_ms: value of the wrong type"},
      {"vlm: {url: 'localhost:8080'}\n", "vlm.url: expected http://HOST:PORT[/PATH]"},
      {"vlm: {url: http://x:1, prompt: 'Is there a sofa'}\n", "vlm.prompt: must contain {target}"},
      {"detector: {url: http://x:1, retries: 50}\n", "detector.retries: expected a value in"},
      {"detector: {url: http://x:1}\nsynonyms: {sofaa: couch}\n", "synonyms: sofaa: unknown"},
      {"simulation_fields: false\n", "sets neither detector.url nor vlm.url"}};
  int k = 0;
  for (const auto& [yaml, message] : bad) {
    const std::string file = dir + "/bad" + std::to_string(++k) + ".yaml";
    std::ofstream(file) << yaml;
    const CliRun r = run(eval + "--perception-config " + file);
    EXPECT_EQ(r.status, 2) << yaml;
    EXPECT_EQ(lines(r.err), 1) << r.err;
    EXPECT_EQ(r.err.rfind("sonar: " + file + ": " + message, 0), 0u) << r.err;
  }
  const CliRun preset = run(eval + "--perception http://127.0.0.1:9 --detector clean");
  EXPECT_EQ(preset.status, 2);
  EXPECT_NE(preset.err.find("--detector"), std::string::npos) << preset.err;
  // The shipped configs load; with nothing listening the run degrades instead of failing.
  for (const char* name : {"perception.yaml", "perception-real.yaml"}) {
    const std::string out = dir + "/" + name;
    const CliRun ok = run("eval --dataset " + ds + " --episodes 1 --max-steps 5 " +
                          "--no-progress --perception http://127.0.0.1:1 --perception-config " +
                          SONAR_SOURCE_DIR + "/configs/" + name + " --out " + out);
    ASSERT_EQ(ok.status, 0) << ok.err;
    const auto summary = nlohmann::json::parse(std::ifstream(out + "/summary.json"));
    EXPECT_EQ(summary["agent_config"]["perception"]["vlm"]["model"], "SmolVLM-500M-Instruct");
    EXPECT_EQ(summary["agent_config"]["perception"]["vlm"]["url"], "http://127.0.0.1:1");
    const auto episode = nlohmann::json::parse(std::ifstream(out + "/episodes.jsonl"));
    EXPECT_GT(episode["agent_info"]["perception_failures"].get<int>(), 0);
  }
  const CliRun port = run("serve-perception --port 70000");
  EXPECT_EQ(port.status, 2);
  EXPECT_EQ(port.err, "sonar: --port: expected 0..65535, got 70000\n");
  EXPECT_FALSE(fs::exists(dir + "/o/summary.json"));
}

TEST(PerceptionCli, PerceiveStatsReportsApAndAbsentRateForEveryPreset) {
  const std::string dir = ::testing::TempDir() + "/perception_cli_stats";
  fs::create_directories(dir);
  std::map<std::string, nlohmann::json> by_preset;
  for (const std::string preset : {"realistic", "clean"}) {
    const std::string out = dir + "/" + preset + ".json";
    const CliRun r =
        run("perceive --stats --split val --frames 20 --detector " + preset + " --out " + out);
    ASSERT_EQ(r.status, 0) << r.err;
    const auto j = nlohmann::json::parse(r.out.substr(r.out.find('{')));
    EXPECT_EQ(j, nlohmann::json::parse(std::ifstream(out)));
    const auto& det = j["detector"];
    EXPECT_EQ(det["name"], "simulated-" + preset);
    for (const char* key : {"ap_mean", "ap50_mean", "absent_confident_rate", "recall_near",
                            "precision_conf_gt_0_7", "precision_all"})
      ASSERT_TRUE(det.contains(key)) << key;
    EXPECT_GT(det["absent_confident_pairs"].get<int>(), 20 * 10);  // most categories are absent
    EXPECT_FALSE(det["ap_by_category"].empty());
    by_preset[preset] = det;
  }
  // Ground truth scores perfectly; the realistic detector does not, and fires on absent ones.
  EXPECT_DOUBLE_EQ(by_preset["clean"]["ap_mean"].get<double>(), 1.0);
  EXPECT_EQ(by_preset["clean"]["absent_confident_rate"].get<double>(), 0.0);
  EXPECT_LT(by_preset["realistic"]["ap_mean"].get<double>(), 0.8);
  EXPECT_GT(by_preset["realistic"]["absent_confident_rate"].get<double>(), 0.0);
  // --preset still works and means the same.
  const CliRun old =
      run("perceive --stats --split val --frames 20 --preset realistic --out " + dir + "/old.json");
  ASSERT_EQ(old.status, 0) << old.err;
  auto same = nlohmann::json::parse(std::ifstream(dir + "/old.json"))["detector"];
  for (auto* det : {&same, &by_preset["realistic"]}) {
    det->erase("detect_ms_median");  // timings differ from run to run
    det->erase("detect_ms_mean");
  }
  EXPECT_EQ(same, by_preset["realistic"]);
}

TEST(PerceptionCli, UnknownDetectorPresetsExitTwoWithOneLine) {
  const std::string dir = ::testing::TempDir() + "/perception_cli_presets";
  fs::create_directories(dir);
  const std::string expected = ": expected clean, default or realistic, got 'bogus'\n";
  const CliRun perceive =
      run("perceive --stats --frames 5 --detector bogus --out " + dir + "/s.json");
  EXPECT_EQ(perceive.status, 2);
  EXPECT_EQ(perceive.err, "sonar: --detector" + expected);
  const CliRun preset = run("perceive --stats --frames 5 --preset bogus --out " + dir + "/s.json");
  EXPECT_EQ(preset.status, 2);
  EXPECT_EQ(preset.err, "sonar: --preset" + expected);
  const CliRun both = run("perceive --stats --frames 5 --preset clean --detector realistic --out " +
                          dir + "/s.json");
  EXPECT_EQ(both.status, 2);
  EXPECT_EQ(lines(both.err), 1) << both.err;
  EXPECT_FALSE(fs::exists(dir + "/s.json"));
  const CliRun serve = run("serve-perception --port 0 --detector bogus");
  EXPECT_EQ(serve.status, 2);
  EXPECT_EQ(serve.err, "sonar: --detector" + expected);
  const std::string ds = valMini(dir);
  const CliRun eval =
      run("eval --dataset " + ds + " --episodes 1 --detector bogus --out " + dir + "/bad");
  EXPECT_EQ(eval.status, 2);
  EXPECT_EQ(eval.err, "sonar: --detector" + expected);
  // The realistic preset runs an episode and is recorded in the summary.
  const CliRun ok = run("eval --dataset " + ds + " --episodes 1 --max-steps 5 --no-progress " +
                        "--detector realistic --out " + dir + "/ok");
  ASSERT_EQ(ok.status, 0) << ok.err;
  const auto summary = nlohmann::json::parse(std::ifstream(dir + "/ok/summary.json"));
  EXPECT_EQ(summary["agent_config"]["detector"], "realistic");
}

}  // namespace
