#pragma once

#include <functional>
#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "sonar/eval/sharding.hpp"

namespace sonar::apps {

/// A subcommand's action, run after parsing; returns the process exit status.
using Action = std::function<int()>;

/// Registers `sonar scene ...`; the chosen command stores its action.
void addSceneCommands(CLI::App& app, Action& action);

/// Registers `sonar scene import-procthor` under `scene`.
void addProcthorImport(CLI::App& scene, Action& action);

/// Registers `sonar render` and `sonar bench render`.
void addRenderCommands(CLI::App& app, Action& action);

/// Registers `sonar dataset make`, `sonar eval` and `sonar compare`.
void addEvalCommands(CLI::App& app, Action& action);

/// Registers `sonar perceive`.
void addPerceiveCommands(CLI::App& app, Action& action);

/// Registers `sonar map`.
void addMapCommands(CLI::App& app, Action& action);
/// Registers `sonar bench map` under `bench`.
void addMapBench(CLI::App& bench, Action& action);

/// Registers `sonar tpm make-data | train | evaluate` and `sonar bench tpm`.
void addTpmCommands(CLI::App& app, Action& action);
void addTpmBench(CLI::App& bench, Action& action);

/// Registers `sonar ablate`.
void addAgentCommands(CLI::App& app, Action& action);
/// `sonar merge` of `sonar ablate --shard` folders: each row merged as eval::mergeShards does
/// (every row checked before any is written), then table.json and table.md as one ablate run.
int mergeAblation(const eval::MergeOptions& options);
/// Registers `sonar demo`.
void addDemoCommand(CLI::App& app, Action& action);
/// Registers `sonar bench step` under `bench`.
void addStepBench(CLI::App& bench, Action& action);
/// Registers `sonar serve-perception`.
void addPerceptionServer(CLI::App& app, Action& action);
/// Prints JSON to stdout and, when `out_path` is non-empty, writes it there atomically.
void emitJson(const nlohmann::json& json, const std::string& out_path);
/// Throws core::InputError naming `flag` when the folder of `path` does not exist.
void requireParentDir(const std::string& path, const std::string& flag);

}  // namespace sonar::apps
