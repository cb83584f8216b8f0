#pragma once

// The timed benchmarks of `sonar bench`, each callable on its own (its subcommand) or all
// together (`sonar bench all`, one JSON with every figure of docs/performance.md).

#include <string>

#include <CLI/CLI.hpp>
#include <nlohmann/json.hpp>

#include "apps/sonar/agent_factory.hpp"
#include "apps/sonar/commands.hpp"

namespace sonar::apps {

struct RenderBenchOptions {
  int frames = 200;  ///< Frames per house along a seeded random walk.
  int houses = 3;    ///< Houses of seeds 1..houses.
  std::string profile = "default";
};
/// Frames per second at 1 and 2 threads, and the reference figure: Embree's traversal alone of
/// the same rays at 2 threads (Mrays/s) and the render's efficiency, the ratio of the two.
nlohmann::json renderBench(const RenderBenchOptions& options);

struct MapBenchOptions {
  int frames = 200, houses = 3;
  double size_m = 60.0;
  std::string profile = "default";
};
/// Fusion map update time per frame along room tours, one core.
nlohmann::json mapBench(const MapBenchOptions& options);

/// TPM inference time for one crop (encode + network), one core.
nlohmann::json tpmBench(const std::string& checkpoint, int frames);

struct StepBenchOptions {
  std::string dataset;  ///< Empty: 3 episodes in each of train houses 1-2 of `profile`.
  AgentOptions agent_flags;
  int episodes = 6, max_steps = 200;
  std::string profile = "default";
};
/// One SONAR agent step and its parts, and the frame rendered for it, one core.
nlohmann::json stepBench(const StepBenchOptions& options);

/// Registers `sonar bench all` under `bench`.
void addBenchAll(CLI::App& bench, Action& action);

}  // namespace sonar::apps
