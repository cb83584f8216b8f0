#include <gtest/gtest.h>

#include <algorithm>
#include <cstring>
#include <filesystem>
#include <fstream>
#include <new>

#include "sonar/core/error.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/prediction/map_encoding.hpp"
#include "sonar/prediction/target_prediction_module.hpp"
#include "test_util.hpp"

namespace sonar::prediction {
namespace {

namespace fs = std::filesystem;

// A synthetic sample: the "toilet" is wherever a "sink" blob is drawn, so the target offset is
// readable from the map and a network can learn it in a few steps.
TpmSample syntheticSample(core::Rng& rng, const TpmInputConfig& cfg) {
  TpmSample s;
  s.input.channels = TpmInputConfig::channels();
  s.input.size = cfg.crop_cells;
  s.input.data.assign(static_cast<std::size_t>(s.input.channels) * cfg.crop_cells * cfg.crop_cells,
                      0);
  const int n = cfg.crop_cells;
  const int r = rng.uniformInt(4, n - 5), c = rng.uniformInt(4, n - 5);
  const int sink = 2 + *core::labelId("sink");
  for (int dr = -2; dr <= 2; ++dr) {
    for (int dc = -2; dc <= 2; ++dc)
      s.input.data[(static_cast<std::size_t>(sink) * n + r + dr) * n + c + dc] = 230;
  }
  for (auto& o : s.target_offset_m) o.setZero();
  const int toilet = *core::labelId("toilet");
  s.target_offset_m[toilet] = Eigen::Vector2f((c + 0.5f - 0.5f * n) * cfg.cell_size_m,
                                              (r + 0.5f - 0.5f * n) * cfg.cell_size_m);
  s.present[toilet] = 1;
  return s;
}

TEST(MapEncoding, SymmetriesMoveMapsAndLabelsTogether) {
  const TpmInputConfig cfg;
  core::Rng rng(3);
  const TpmSample s = syntheticSample(rng, cfg);
  const int toilet = *core::labelId("toilet"), sink = 2 + *core::labelId("sink");
  for (int k = 0; k < 4; ++k) {
    for (bool mirror : {false, true}) {
      const TpmSample t = transformSample(s, k, mirror);
      // The label still points at the blob's centre.
      const Eigen::Vector2f o = t.target_offset_m[toilet] / cfg.cell_size_m;
      const int c = static_cast<int>(std::floor(o.x() + 0.5f * cfg.crop_cells));
      const int r = static_cast<int>(std::floor(o.y() + 0.5f * cfg.crop_cells));
      EXPECT_GT(t.input.at(sink, r, c), 0.8f) << "k " << k << " mirror " << mirror;
      EXPECT_NEAR(t.target_offset_m[toilet].norm(), s.target_offset_m[toilet].norm(), 1e-5);
    }
  }
}

TEST(MapEncoding, ExcludedCellsLeaveOutTheirLabelOnly) {
  // A toilet and a sink on one 0.4 m crop cell's 5 cm cells, another toilet 2 m away. Excluding
  // the first cell's fine cells (a rejected lock there) drops its toilet and keeps its sink and
  // the other toilet; excluding the sink's label drops nothing of the toilets.
  mapping::FusionMaps m;
  const int n = 200;
  m.geometry = core::GridGeometry(Eigen::Vector2d::Zero(), 0.05, n, n);
  m.obstacle = mapping::FusionMaps::ByteLayer::Zero(n, n);
  m.explored = mapping::FusionMaps::ByteLayer::Ones(n, n);
  m.multi_label = mapping::FusionMaps::LabelLayer::Constant(n, n, mapping::kNoLabel);
  m.multi_confidence = mapping::FusionMaps::FloatLayer::Zero(n, n);
  const int toilet = *core::labelId("toilet"), sink = *core::labelId("sink");
  const Eigen::Vector2d agent(5.0, 5.0), rejected(6.1, 5.1), other(5.1, 7.1);
  const auto put = [&](const Eigen::Vector2d& p, int label) {
    const core::CellIndex c = m.geometry.index(p);
    m.multi_label(c.row, c.col) = static_cast<std::int16_t>(label);
    m.multi_confidence(c.row, c.col) = 0.9f;
  };
  put(rejected, toilet);
  put(rejected + Eigen::Vector2d(0.05, 0.0), sink);
  put(other, toilet);
  std::vector<std::uint8_t> cells(static_cast<std::size_t>(m.geometry.size()), 0);
  const core::CellIndex rc = m.geometry.index(rejected);
  for (int dr = -3; dr <= 3; ++dr) {
    for (int dc = -3; dc <= 3; ++dc) cells[m.geometry.linear({rc.row + dr, rc.col + dc})] = 1;
  }
  const TpmInputConfig cfg;
  const auto cellOf = [&](const Eigen::Vector2d& p) {
    const Eigen::Vector2d o = (p - agent) / cfg.cell_size_m;
    return std::pair<int, int>(static_cast<int>(std::floor(o.y() + 0.5 * cfg.crop_cells)),
                               static_cast<int>(std::floor(o.x() + 0.5 * cfg.crop_cells)));
  };
  const auto [rr, rcol] = cellOf(rejected);
  const auto [orow, ocol] = cellOf(other);
  const EncodedMap all = encodeMaps(m, agent, cfg);
  EXPECT_GT(all.at(2 + toilet, rr, rcol), 0.85f);
  EXPECT_GT(all.at(2 + sink, rr, rcol), 0.85f);
  const EncodedMap without = encodeMaps(m, agent, cfg, {&cells, toilet});
  EXPECT_EQ(without.at(2 + toilet, rr, rcol), 0.0f);
  EXPECT_GT(without.at(2 + sink, rr, rcol), 0.85f);
  EXPECT_GT(without.at(2 + toilet, orow, ocol), 0.85f);
  const EncodedMap sinks_out = encodeMaps(m, agent, cfg, {&cells, sink});
  EXPECT_GT(sinks_out.at(2 + toilet, rr, rcol), 0.85f);
  EXPECT_EQ(sinks_out.at(2 + sink, rr, rcol), 0.0f);
  EXPECT_EQ(std::count(without.data.begin(), without.data.end(), 0) -
                std::count(all.data.begin(), all.data.end(), 0),
            1);
}

TEST(MapEncoding, ASampleStartsWithZeroOffsetsWhateverTheMemoryHeld) {
  // Sample files once carried whatever the stack held for the categories a house lacks; a
  // non-finite one made the file unreadable. Build a sample over memory full of NaN bytes.
  alignas(TpmSample) unsigned char memory[sizeof(TpmSample)];
  std::memset(memory, 0xFF, sizeof(memory));
  auto* s = new (memory) TpmSample;
  for (const Eigen::Vector2f& o : s->target_offset_m) EXPECT_EQ(o, Eigen::Vector2f::Zero());
  s->~TpmSample();
}

TEST(MapEncoding, SampleFilesRoundTripAndRejectTruncation) {
  const TpmInputConfig cfg;
  core::Rng rng(4);
  std::vector<TpmSample> samples;
  for (int i = 0; i < 3; ++i) samples.push_back(syntheticSample(rng, cfg));
  const std::string path = ::testing::TempDir() + "/samples.bin";
  writeSamples(samples, cfg, path);
  const auto back = readSamples(path, cfg);
  ASSERT_EQ(back.size(), 3u);
  EXPECT_EQ(back[2].input.data, samples[2].input.data);
  EXPECT_EQ(back[1].target_offset_m[*core::labelId("toilet")],
            samples[1].target_offset_m[*core::labelId("toilet")]);
  fs::resize_file(path, fs::file_size(path) - 100);
  EXPECT_EQ(test::errorOf([&] { readSamples(path, cfg); }),
            path + ": header.count: 3 samples do not fit in the file (truncated?)");
}

/// The header as writeSamples lays it out, with fields to corrupt.
std::string sampleHeader(std::uint32_t channels, std::uint32_t size, double cell,
                         std::uint64_t count) {
  std::string h = "SONARTPM";
  auto put = [&](const auto& v) { h.append(reinterpret_cast<const char*>(&v), sizeof(v)); };
  put(std::uint32_t{1});
  put(channels);
  put(size);
  put(cell);
  put(count);
  return h;
}

TEST(MapEncoding, CorruptSampleHeadersAreRejectedBeforeAnyAllocation) {
  const std::string path = ::testing::TempDir() + "/bad_samples.bin";
  const auto channels = static_cast<std::uint32_t>(TpmInputConfig::channels());
  auto errorFor = [&](const std::string& bytes) {
    std::ofstream(path, std::ios::binary | std::ios::trunc) << bytes;
    return test::errorOf([&] { readSampleInput(path); });
  };
  // A count of 2^62 samples in a file of 36 bytes: refused, not allocated (it was).
  EXPECT_EQ(errorFor(sampleHeader(channels, 64, 0.4, std::uint64_t{1} << 62)),
            path +
                ": header.count: 4611686018427387904 samples do not fit in the file "
                "(truncated?)");
  EXPECT_EQ(errorFor(sampleHeader(channels + 1, 64, 0.4, 0)),
            path + ": header.channels: expected " + std::to_string(channels));
  EXPECT_EQ(errorFor(sampleHeader(channels, 4000000000u, 0.4, 0)),
            path + ": header.crop_cells: expected a multiple of 8 in 16..256");
  EXPECT_EQ(errorFor(sampleHeader(channels, 64, std::nan(""), 0)),
            path + ": header.cell_size_m: expected a size in (0, 10] m");
  EXPECT_EQ(errorFor(sampleHeader(channels, 64, 0.4, 0)), "(no error)");  // no samples is fine
}

TEST(TargetPrediction, SmokeTrainingLowersTheLoss) {
  const TpmInputConfig cfg;
  core::Rng rng(5);
  std::vector<TpmSample> train, val;
  for (int i = 0; i < 192; ++i) train.push_back(syntheticSample(rng, cfg));
  for (int i = 0; i < 32; ++i) val.push_back(syntheticSample(rng, cfg));
  TpmTrainConfig config;
  config.epochs = 6;
  config.batch_size = 32;
  config.learning_rate = 3e-3;
  config.augment = false;
  const std::string path = ::testing::TempDir() + "/smoke_tpm.pt";
  const auto log = trainTpm(train, val, cfg, config, path);
  ASSERT_EQ(log.size(), 6u);
  EXPECT_LT(log.back().train_loss, 0.7 * log.front().train_loss);
  const TargetPredictor predictor(path);
  const auto offsets = predictor.predictOffsets(val.front().input);
  for (const auto& o : offsets) EXPECT_TRUE(std::isfinite(o.x()) && std::isfinite(o.y()));
}

TEST(TargetPrediction, CommittedCheckpointLoadsAndPredictsFiniteOffsets) {
  const std::string path = std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt";
  ASSERT_TRUE(fs::exists(path)) << "the trained TPM must be committed under models/tpm/";
  const TargetPredictor predictor(path);
  EXPECT_EQ(predictor.inputConfig().crop_cells, TpmInputConfig{}.crop_cells);
  core::Rng rng(6);
  const auto offsets =
      predictor.predictOffsets(syntheticSample(rng, predictor.inputConfig()).input);
  ASSERT_EQ(offsets.size(), static_cast<std::size_t>(core::kNumGoalCategories));
  for (const auto& o : offsets) {
    EXPECT_TRUE(std::isfinite(o.x()) && std::isfinite(o.y()));
    EXPECT_LT(o.norm(), 50.0);  // inside any plausible house
  }
}

TEST(TargetPrediction, CorruptOrMissingCheckpointIsAClearError) {
  const std::string dir = ::testing::TempDir();
  EXPECT_NE(
      test::errorOf([&] { TargetPredictor(dir + "/nope.pt"); }).find("TPM checkpoint not found"),
      std::string::npos);
  std::ofstream(dir + "/corrupt.pt") << "this is not a torch archive";
  EXPECT_EQ(test::errorOf([&] { TargetPredictor(dir + "/corrupt.pt"); }),
            dir + "/corrupt.pt: not a readable TPM checkpoint (corrupt or truncated)");
  // A truncated copy of a real checkpoint.
  const std::string real = std::string(SONAR_SOURCE_DIR) + "/models/tpm/tpm.pt";
  std::ifstream in(real, std::ios::binary);
  std::string bytes((std::istreambuf_iterator<char>(in)), std::istreambuf_iterator<char>());
  std::ofstream(dir + "/cut.pt", std::ios::binary) << bytes.substr(0, bytes.size() / 3);
  EXPECT_THROW(TargetPredictor(dir + "/cut.pt"), core::InputError);
}

TEST(DistanceMap, EuclideanToNearestPoint) {
  const core::GridGeometry g({-1.0, -1.0}, 0.5, 4, 4);
  const auto d = distanceMap(g, {{0.25, 0.25}, {-0.75, -0.75}}, {0, 0}, {3, 3});
  EXPECT_FLOAT_EQ(d(2, 2), 0.0f);
  EXPECT_FLOAT_EQ(d(0, 0), 0.0f);
  EXPECT_NEAR(d(3, 3), std::hypot(0.5, 0.5), 1e-6);
}

}  // namespace
}  // namespace sonar::prediction
