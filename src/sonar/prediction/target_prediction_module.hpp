#pragma once

// The Target Prediction Module (paper §3.3). This header is free of libtorch; only the .cpp
// files of this module include it.

#include <array>
#include <functional>
#include <memory>
#include <string>
#include <vector>

#include <Eigen/Core>
#include <nlohmann/json.hpp>

#include "sonar/prediction/map_encoding.hpp"

namespace sonar::prediction {

/// Training settings (defaults are the committed run's).
struct TpmTrainConfig {
  int epochs = 12;
  int batch_size = 64;
  double learning_rate = 2e-3;
  double weight_decay = 1e-4;
  std::uint64_t seed = 1;
  int threads = 2;
  int max_batches = 0;  ///< > 0: stop after this many batches in all (smoke tests).
  bool augment = true;  ///< Random rotations by k·90° and mirrors.
};

struct EpochLog {
  int epoch = 0;
  double train_loss = 0.0;
  double val_loss = 0.0;
  double val_median_error_m = 0.0;
  double seconds = 0.0;
};

/// Per-category mean offset of the target from the agent over a sample set (baseline d).
std::array<Eigen::Vector2f, core::kNumGoalCategories> meanOffsets(
    const std::vector<TpmSample>& samples);

/// Trains a fresh network with Adam and MSE on present categories' normalised offsets; writes
/// the checkpoint (weights + the input encoding it expects). Calls `on_epoch` after each epoch.
std::vector<EpochLog> trainTpm(const std::vector<TpmSample>& train,
                               const std::vector<TpmSample>& val, const TpmInputConfig& input,
                               const TpmTrainConfig& config, const std::string& checkpoint_path,
                               const std::function<void(const EpochLog&)>& on_epoch = {});

/// A loaded TPM. Loading checks the file and its encoding; a missing, corrupt or mismatched
/// checkpoint throws core::InputError naming the file (never runs with random weights).
class TargetPredictor {
 public:
  explicit TargetPredictor(const std::string& checkpoint_path, int threads = 1);
  ~TargetPredictor();
  TargetPredictor(TargetPredictor&&) noexcept;
  TargetPredictor& operator=(TargetPredictor&&) noexcept;

  /// Predicted offset of each goal category's nearest instance from the agent, map frame [m].
  std::array<Eigen::Vector2d, core::kNumGoalCategories> predictOffsets(
      const EncodedMap& input) const;
  /// Predicted target position of `category` in the map frame, from the current maps (without
  /// the cells of the category `excluded` holds, when given: encodeMaps).
  Eigen::Vector2d predictTarget(const mapping::FusionMaps& maps, const Eigen::Vector2d& agent_m,
                                int category,
                                const std::vector<std::uint8_t>* excluded = nullptr) const;
  /// The same for a batch of inputs (evaluation).
  std::vector<std::array<Eigen::Vector2d, core::kNumGoalCategories>> predictBatch(
      const std::vector<const EncodedMap*>& inputs) const;
  const TpmInputConfig& inputConfig() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Median and mean distance errors [m] per category and overall for the TPM and baselines
/// (agent position, nearest frontier cell, frontier centroid, training mean offset) on
/// samples; DESIGN.md §5 keys.
nlohmann::json evaluateTpm(
    const TargetPredictor& predictor, const std::vector<TpmSample>& samples,
    const std::array<Eigen::Vector2f, core::kNumGoalCategories>& train_mean_offsets);

}  // namespace sonar::prediction
