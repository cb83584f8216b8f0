#include "apps/sonar/agent_factory.hpp"

#include <cstdio>
#include <memory>
#include <optional>

#include "apps/sonar/agent_config_io.hpp"
#include "apps/sonar/perception_config_io.hpp"
#include "sonar/core/error.hpp"
#include "sonar/core/gzip_io.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/eval/oracle_agent.hpp"
#include "sonar/perception/http_backends.hpp"
#include "sonar/perception/simulated_detector.hpp"
#include "sonar/perception/simulated_vlm.hpp"
#include "sonar/policy/random_agent.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "sonar/sim/house_priors.hpp"

namespace sonar::apps {

namespace {

/// The detector an agent uses: the HTTP client when a detector URL is set, else simulated.
std::unique_ptr<perception::Detector> makeDetector(
    const perception::SimulatedDetectorConfig& simulated,
    const std::optional<PerceptionConfig>& http) {
  if (http && !http->detector.service.url.empty())
    return std::make_unique<perception::HttpDetector>(http->detector);
  return std::make_unique<perception::SimulatedDetector>(simulated);
}

/// The VLM an agent uses: the HTTP client when a VLM URL is set, else simulated, with the
/// errors it shares with the simulated detector's preset (perception::vlmFor).
std::unique_ptr<perception::VlmScorer> makeVlm(const perception::RelatednessTable& relatedness,
                                               const perception::SimulatedDetectorConfig& detector,
                                               const std::optional<PerceptionConfig>& http) {
  if (http && !http->vlm.service.url.empty())
    return std::make_unique<perception::HttpVlm>(http->vlm);
  return std::make_unique<perception::SimulatedVlm>(relatedness, perception::vlmFor(detector));
}

std::string detectorName(const AgentOptions& o) {
  return o.detector.empty() ? "default" : o.detector;
}

/// Whether the agent runs the TPM: DAR exploration with the TPM component on.
bool usesTpm(const policy::SonarAgentConfig& config) {
  return config.exploration == policy::Exploration::kDar && config.components.tpm;
}

std::string tpmCheckpoint(const AgentOptions& o) {
  return o.tpm_checkpoint.empty() ? defaultTpmCheckpoint() : o.tpm_checkpoint;
}

/// FNV-1a hash of a file's bytes in hex: tells two checkpoints at the same path apart.
std::string fileFingerprint(const std::string& path) {
  char hex[17];
  std::snprintf(hex, sizeof hex, "%016llx",
                static_cast<unsigned long long>(core::hashString(core::readFileBytes(path))));
  return hex;
}

/// What a run records about a SONAR, frontier or fbe agent (see AgentSetup::run_config).
nlohmann::json runConfigJson(const AgentOptions& o, const policy::SonarAgentConfig& config,
                             const std::optional<PerceptionConfig>& http) {
  nlohmann::json out = agentConfigJson(config);
  if (usesTpm(config)) {
    const std::string checkpoint = tpmCheckpoint(o);
    out["tpm_checkpoint"] = checkpoint;
    out["tpm_checkpoint_fnv1a"] = fileFingerprint(checkpoint);
  }
  if (http) out["perception"] = perceptionConfigJson(*http);
  if (!http || http->detector.service.url.empty()) out["detector"] = detectorName(o);
  // Recorded only off the default, so runs from before profiles existed resume unchanged.
  if (o.profile != "default") out["profile"] = o.profile;
  return out;
}

}  // namespace

bool applyDatasetDefaults(const nlohmann::json& info, AgentOptions& o) {
  if (!info.is_object()) return false;
  const AgentOptions before = o;
  if (o.detector.empty() && info.contains("detector") && info["detector"].is_string())
    o.detector = info["detector"].get<std::string>();
  if (info.contains("profile") && info["profile"].is_string())
    o.profile = info["profile"].get<std::string>();
  return o.detector != before.detector || o.profile != before.profile;
}

EvalSetup setUpEval(AgentOptions& options, const std::string& dataset_path) {
  EvalSetup s;
  s.agent = makeAgent(options);
  s.dataset = eval::loadDataset(dataset_path);
  if (applyDatasetDefaults(s.dataset.info, options)) s.agent = makeAgent(options);
  return s;
}

std::string defaultTpmCheckpoint() { return std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt"; }

perception::RelatednessTable relatednessForProfile(const std::string& profile) {
  return perception::RelatednessTable::fromLabelGivenRoom(
      sim::labelGivenRoomType(sim::housePriorsForProfile(profile, "dataset info.profile")));
}

void addAgentFlags(CLI::App& command, AgentOptions& o) {
  command.add_option("--detector", o.detector,
                     "Simulated detector preset: default, clean or realistic (default: the "
                     "dataset's, realistic on the hard splits)");
  command.add_option("--tpm", o.tpm_checkpoint, "TPM checkpoint (default: models/tpm/tpm.pt)");
  command.add_option("--config", o.config_file,
                     "YAML overrides of the agent config (see configs/sonar.yaml)");
  command.add_option("--perception", o.perception_url,
                     "Detector and VLM services at this URL, e.g. http://127.0.0.1:8090 "
                     "(docs/perception-protocol.md)");
  command.add_option("--perception-config", o.perception_config,
                     "YAML settings of the perception services (see configs/perception.yaml)");
}

void addRunFlags(CLI::App& command, RunFlags& f) {
  command.add_option("--episodes", f.episodes, "Only the first N episodes");
  command.add_option("--jobs", f.jobs, "Worker threads (results are identical for any value)");
  command.add_option("--seed", f.seed, "Run seed");
  command.add_option("--max-steps", f.max_steps, "Step limit (default 500)");
  command.add_option("--shard", f.shard,
                     "Run only shard K of N (K/N), a fixed part of the episodes chosen by id; "
                     "join the shards with sonar merge (docs/cluster.md)");
  command.add_flag("--mpi", f.mpi,
                   "Run on the ranks of mpirun: rank 0 writes the output and hands out episodes "
                   "(docs/cluster.md)");
  command.add_option("--mpi-block", f.mpi_block, "Episodes per MPI work request (default 4)");
  command.add_flag("--resume", f.resume, "Keep finished episodes in --out and continue");
  command.add_flag("--no-progress", f.no_progress, "No progress line");
}

void applyRunFlags(const RunFlags& f, eval::RunnerConfig& config) {
  if (f.episodes < 0) throw core::InputError("--episodes", "", "expected a non-negative integer");
  if (f.max_steps <= 0) throw core::InputError("--max-steps", "", "expected a positive integer");
  if (!f.shard.empty()) config.shard = eval::parseShard(f.shard);
  config.jobs = f.jobs;
  config.max_episodes = f.episodes;
  config.max_steps = f.max_steps;
  config.seed = f.seed;
  config.resume = f.resume;
  config.progress = !f.no_progress;
}

policy::SonarAgentConfig sonarAgentConfig(const AgentOptions& o) {
  policy::SonarAgentConfig config;
  if (!o.config_file.empty()) applyAgentConfigFile(o.config_file, config);
  config.components = policy::componentsWithout(o.disabled, "--disable");
  if (o.agent == "frontier" || o.agent == "fbe")
    config.exploration = policy::Exploration::kNearestFrontier;
  if (o.agent == "fbe") config.targeting = policy::Targeting::kFirstDetection;
  return config;
}

AgentSetup makeAgent(const AgentOptions& o) {
  // Checked for every agent, so a bad URL or file fails even where perception is not used.
  const std::optional<PerceptionConfig> http =
      perceptionConfig(o.perception_url, o.perception_config);
  const bool map_agent = o.agent == "sonar" || o.agent == "frontier" || o.agent == "fbe";
  for (const std::string& name : o.disabled) {
    if (o.agent != "sonar" && !(map_agent && name == "FLOORS"))
      throw core::InputError("--disable", "",
                             "only the sonar agent has components to disable (frontier and fbe: "
                             "FLOORS only)");
  }
  if (o.agent == "random")
    return {[](const eval::Privileged&) { return std::make_unique<policy::RandomAgent>(); },
            nullptr};
  if (o.agent == "oracle")
    return {[](const eval::Privileged& p) { return std::make_unique<eval::OracleAgent>(p); },
            nullptr};
  if (o.agent != "sonar" && o.agent != "frontier" && o.agent != "fbe") {
    throw core::InputError(
        "--agent", "", "expected sonar, frontier, fbe, oracle or random, got '" + o.agent + "'");
  }
  const policy::SonarAgentConfig config = sonarAgentConfig(o);
  const perception::SimulatedDetectorConfig detector =
      perception::detectorPreset(detectorName(o), "--detector");
  if (http && !http->detector.service.url.empty() && !o.detector.empty() &&
      o.detector != "default") {
    throw core::InputError("--detector", "",
                           "selects a simulated preset; the detector service decides with "
                           "--perception (see sonar serve-perception --detector)");
  }
  const bool needs_tpm = usesTpm(config);
  const std::string checkpoint = tpmCheckpoint(o);
  // Load once now so a bad checkpoint fails before any episode runs; each worker loads its own
  // copy (one libtorch thread each).
  if (needs_tpm) prediction::TargetPredictor check(checkpoint, 1);
  const auto relatedness =
      std::make_shared<perception::RelatednessTable>(relatednessForProfile(o.profile));
  AgentSetup setup;
  setup.factory = [config, detector, needs_tpm, checkpoint, relatedness,
                   http](const eval::Privileged&) {
    std::shared_ptr<const prediction::TargetPredictor> tpm;
    if (needs_tpm) tpm = std::make_shared<prediction::TargetPredictor>(checkpoint, 1);
    return std::make_unique<policy::SonarAgent>(config, makeDetector(detector, http),
                                                makeVlm(*relatedness, detector, http), tpm);
  };
  setup.run_config = runConfigJson(o, config, http);
  return setup;
}

}  // namespace sonar::apps
