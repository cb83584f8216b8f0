#pragma once

#include <array>
#include <cstdint>
#include <string>
#include <vector>

#include <Eigen/Core>

#include "sonar/core/categories.hpp"
#include "sonar/mapping/fusion_map_builder.hpp"

namespace sonar::prediction {

/// How the TPM sees the maps: a square crop centred on the agent, axis-aligned with the map
/// frame, downsampled from 5 cm to `cell_size_m` cells.
struct TpmInputConfig {
  int crop_cells = 64;       ///< Crop side in TPM cells.
  double cell_size_m = 0.4;  ///< 64 x 0.4 m = a 25.6 m square: most of any house.
  /// Channels: 0 obstacle share, 1 explored share, 2.. one per object label (the highest
  /// CMap_multi among the cell's 5 cm cells with that label; times the cell's mean VLM score
  /// when the maps keep one, FusionMaps::checkedMultiConfidence), last the agent's cell.
  static int channels() { return 2 + static_cast<int>(core::objectLabels().size()) + 1; }
  double halfExtentM() const { return 0.5 * crop_cells * cell_size_m; }

  /// The crops the network takes: a multiple of 8 (its three 2x poolings) in 16..256.
  static bool validCrop(double cells);
  static constexpr const char* kCropRule = "expected a multiple of 8 in 16..256";
  /// The (crop, cell size) a file states, checked before anything is sized from it: throws
  /// core::InputError(file, "<prefix>.crop_cells" / "<prefix>.cell_size_m") unless the crop is
  /// valid and the cell size in (0, 10] m.
  static TpmInputConfig fromFile(double crop_cells, double cell_size_m, const std::string& file,
                                 const std::string& prefix);
};

/// An encoded crop, channel-major [C][row][col] with row along +y; values 0..255 (x/255).
struct EncodedMap {
  int channels = 0;
  int size = 0;
  std::vector<std::uint8_t> data;
  float at(int c, int r, int col) const {
    return data[(static_cast<std::size_t>(c) * size + r) * size + col] / 255.0f;
  }
};

/// Cells whose `label` the encoding leaves out: where the agent went to see an object of that
/// label and found none (a rejected lock), the map's evidence for it is known to be false.
struct LabelExclusion {
  const std::vector<std::uint8_t>* cells = nullptr;  ///< Per map cell; non-zero: left out.
  int label = -1;
};

/// Encodes the builder's maps around `agent_m` (map frame [m]), without `excluded`'s cells of
/// its label when given.
EncodedMap encodeMaps(const mapping::FusionMaps& maps, const Eigen::Vector2d& agent_m,
                      const TpmInputConfig& config = {}, const LabelExclusion& excluded = {});

/// One training or evaluation example.
struct TpmSample {
  using Offsets = std::array<Eigen::Vector2f, core::kNumGoalCategories>;
  /// All zero (Eigen's vectors are not zeroed by their default constructor).
  static Offsets zeroOffsets() {
    Offsets o;
    o.fill(Eigen::Vector2f::Zero());
    return o;
  }

  EncodedMap input;
  /// Per goal category: ground-truth position of its geodesically nearest instance relative
  /// to the agent, map frame [m]; `present` is 0 where the house has none (the offset is 0).
  Offsets target_offset_m = zeroOffsets();
  std::array<std::uint8_t, core::kNumGoalCategories> present{};
  Eigen::Vector2f nearest_frontier_m = Eigen::Vector2f::Zero();   ///< Baseline (b), relative.
  Eigen::Vector2f frontier_centroid_m = Eigen::Vector2f::Zero();  ///< Baseline (c), relative.
  std::uint8_t has_frontier = 0;
  std::uint32_t house_seed = 0;
};

/// Sample files: "SONARTPM" magic, version, channels, size, cell size, count, then samples.
/// Throws core::InputError naming the file when it is truncated, of another version or shape.
void writeSamples(const std::vector<TpmSample>& samples, const TpmInputConfig& config,
                  const std::string& path);
std::vector<TpmSample> readSamples(const std::string& path, const TpmInputConfig& expected);
/// The input encoding a sample file was made for (its header), checked as readSamples does.
TpmInputConfig readSampleInput(const std::string& path);

/// Applies one of the 8 symmetries of the square (rotation by k·90°, then a mirror) to a
/// sample's input and every offset, so maps and labels stay consistent. k in 0..3.
TpmSample transformSample(const TpmSample& sample, int quarter_turns, bool mirror);

/// Distance map D of the paper (§3.4 item 1): per cell, the Euclidean distance [m] to the
/// nearest of `points_m` (map frame), over `geometry`; cells outside [lo, hi] get +inf.
mapping::FusionMaps::FloatLayer distanceMap(const core::GridGeometry& geometry,
                                            const std::vector<Eigen::Vector2d>& points_m,
                                            const core::CellIndex& lo, const core::CellIndex& hi);

}  // namespace sonar::prediction
