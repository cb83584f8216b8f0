// The TPM network, training and inference: the only translation unit that includes libtorch.

#include "sonar/prediction/target_prediction_module.hpp"

#include <torch/torch.h>

#include <algorithm>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <limits>
#include <map>
#include <numeric>

#include "sonar/core/error.hpp"
#include "sonar/core/rng.hpp"
#include "sonar/core/statistics.hpp"

namespace sonar::prediction {

namespace {

constexpr std::int64_t kCheckpointVersion = 1;

torch::nn::Sequential convBlock(int in, int out, int convs, int kernel = 3) {
  torch::nn::Sequential s;
  for (int i = 0; i < convs; ++i) {
    s->push_back(torch::nn::Conv2d(
        torch::nn::Conv2dOptions(i == 0 ? in : out, out, kernel).padding(kernel / 2).bias(false)));
    // GroupNorm rather than BatchNorm: the same in training and inference, whatever the batch.
    s->push_back(torch::nn::GroupNorm(torch::nn::GroupNormOptions(std::max(1, out / 8), out)));
    s->push_back(torch::nn::ReLU());
  }
  return s;
}

}  // namespace

/// 1x1 embedding of the C map channels plus two coordinate channels (CoordConv), a
/// multi-scale encoder of conv blocks with max-pool downsampling (64 -> 32 -> 16 -> 8 cells), a
/// decoder of convolutions that upsamples the 8 x 8 features back to 16 x 16 and joins the
/// encoder's 16 x 16 features (U-Net skip, merged by a 1x1 block), and two pooled read-outs
/// summed per target:
///  - soft-argmax pooling: a score map per goal category over the 16 x 16 grid, softmax, and
///    the expected cell position (where the evidence points);
///  - global average pooling and a fully connected layer (paper §3.3), which also reaches
///    targets outside the crop.
/// Output: 21 x 2 offsets normalised by the crop's half extent. About 38 M multiply-adds.
struct TpmNetImpl : torch::nn::Module {
  explicit TpmNetImpl(int channels)
      : embed(torch::nn::Conv2dOptions(channels + 2, 16, 1)),
        enc1(convBlock(16, 32, 1)),
        enc2(convBlock(32, 64, 2)),
        enc3(convBlock(64, 128, 1)),
        dec(convBlock(128, 128, 1)),
        up(convBlock(128 + 64, 64, 1, 1)),
        heat(torch::nn::Conv2dOptions(64, core::kNumGoalCategories, 1)),
        fc(128, core::kNumGoalCategories * 2) {
    register_module("embed", embed);
    register_module("enc1", enc1);
    register_module("enc2", enc2);
    register_module("enc3", enc3);
    register_module("dec", dec);
    register_module("up", up);
    register_module("heat", heat);
    register_module("fc", fc);
  }
  torch::Tensor forward(torch::Tensor x) {
    const auto n = x.size(0), h = x.size(2), w = x.size(3);
    auto ys = torch::linspace(-1.0, 1.0, h).view({1, 1, h, 1}).expand({n, 1, h, w});
    auto xs = torch::linspace(-1.0, 1.0, w).view({1, 1, 1, w}).expand({n, 1, h, w});
    x = torch::relu(embed(torch::cat({x, xs, ys}, 1)));
    x = enc1->forward(torch::max_pool2d(x, 2));                // 32 x 32
    const auto skip = enc2->forward(torch::max_pool2d(x, 2));  // 16 x 16
    x = enc3->forward(torch::max_pool2d(skip, 2));             // 8 x 8
    x = dec->forward(x);
    const auto pooled =
        fc(torch::adaptive_avg_pool2d(x, {1, 1}).flatten(1)).view({n, core::kNumGoalCategories, 2});
    auto u = torch::upsample_nearest2d(x, std::vector<int64_t>{skip.size(2), skip.size(3)});
    u = up->forward(torch::cat({u, skip}, 1));
    const auto hs = skip.size(2), ws = skip.size(3);
    const auto prob = torch::softmax(heat(u).view({n, core::kNumGoalCategories, hs * ws}), 2);
    // Cell centres of the 16 x 16 grid in the offset units: (index + 0.5) / size * 2 - 1.
    const auto cy = ((torch::arange(hs).to(torch::kFloat32) + 0.5) / hs * 2 - 1)
                        .view({hs, 1})
                        .expand({hs, ws})
                        .reshape({hs * ws});
    const auto cx = ((torch::arange(ws).to(torch::kFloat32) + 0.5) / ws * 2 - 1)
                        .view({1, ws})
                        .expand({hs, ws})
                        .reshape({hs * ws});
    const auto ex = (prob * cx).sum(2), ey = (prob * cy).sum(2);
    return torch::stack({ex, ey}, 2) + pooled;
  }
  torch::nn::Conv2d embed;
  torch::nn::Sequential enc1, enc2, enc3, dec, up;
  torch::nn::Conv2d heat;
  torch::nn::Linear fc;
};
TORCH_MODULE(TpmNet);

namespace {

torch::Tensor inputTensor(const std::vector<const EncodedMap*>& inputs) {
  const int c = inputs.front()->channels, s = inputs.front()->size;
  auto t = torch::empty({static_cast<long>(inputs.size()), c, s, s}, torch::kUInt8);
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    std::memcpy(t[static_cast<long>(i)].data_ptr<std::uint8_t>(), inputs[i]->data.data(),
                inputs[i]->data.size());
  }
  return t.to(torch::kFloat32).div_(255.0f);
}

std::pair<torch::Tensor, torch::Tensor> labelTensors(const std::vector<const TpmSample*>& batch,
                                                     double scale) {
  auto y = torch::zeros({static_cast<long>(batch.size()), core::kNumGoalCategories, 2});
  auto m = torch::zeros({static_cast<long>(batch.size()), core::kNumGoalCategories, 1});
  auto ya = y.accessor<float, 3>();
  auto ma = m.accessor<float, 3>();
  for (std::size_t i = 0; i < batch.size(); ++i) {
    for (int k = 0; k < core::kNumGoalCategories; ++k) {
      if (!batch[i]->present[k]) continue;
      ya[i][k][0] = static_cast<float>(batch[i]->target_offset_m[k].x() / scale);
      ya[i][k][1] = static_cast<float>(batch[i]->target_offset_m[k].y() / scale);
      ma[i][k][0] = 1.0f;
    }
  }
  return {y, m};
}

// Masked MSE over present categories (mean over their coordinates).
torch::Tensor maskedMse(const torch::Tensor& pred, const torch::Tensor& y, const torch::Tensor& m) {
  const auto diff = (pred - y) * m;
  return diff.pow(2).sum() / (2.0 * m.sum()).clamp_min(1.0);
}

void saveCheckpoint(TpmNet& net, const TpmInputConfig& input, const std::string& path) {
  torch::serialize::OutputArchive archive;
  net->save(archive);
  archive.write("sonar_version", torch::tensor({kCheckpointVersion}));
  archive.write("sonar_input",
                torch::tensor({static_cast<double>(TpmInputConfig::channels()),
                               static_cast<double>(input.crop_cells), input.cell_size_m},
                              torch::kFloat64));
  const std::string tmp = path + ".tmp";
  archive.save_to(tmp);
  std::filesystem::rename(tmp, path);
}

double median(const std::vector<double>& v) { return core::quantile(v, 0.5); }

}  // namespace

std::array<Eigen::Vector2f, core::kNumGoalCategories> meanOffsets(
    const std::vector<TpmSample>& samples) {
  std::array<Eigen::Vector2f, core::kNumGoalCategories> mean;
  std::array<int, core::kNumGoalCategories> n{};
  for (auto& m : mean) m.setZero();
  for (const auto& s : samples) {
    for (int k = 0; k < core::kNumGoalCategories; ++k) {
      if (!s.present[k]) continue;
      mean[k] += s.target_offset_m[k];
      ++n[k];
    }
  }
  for (int k = 0; k < core::kNumGoalCategories; ++k) {
    if (n[k] > 0) mean[k] /= static_cast<float>(n[k]);
  }
  return mean;
}

std::vector<EpochLog> trainTpm(const std::vector<TpmSample>& train,
                               const std::vector<TpmSample>& val, const TpmInputConfig& input,
                               const TpmTrainConfig& config, const std::string& checkpoint_path,
                               const std::function<void(const EpochLog&)>& on_epoch) {
  if (train.empty()) throw core::InputError("--data", "", "no training samples");
  torch::manual_seed(config.seed);
  torch::set_num_threads(std::max(1, config.threads));
  TpmNet net(TpmInputConfig::channels());
  torch::optim::Adam opt(
      net->parameters(),
      torch::optim::AdamOptions(config.learning_rate).weight_decay(config.weight_decay));
  const double scale = input.halfExtentM();
  core::Rng rng(config.seed);
  std::vector<std::size_t> order(train.size());
  std::iota(order.begin(), order.end(), 0);
  std::vector<EpochLog> log;
  int batches = 0;
  for (int epoch = 1; epoch <= config.epochs; ++epoch) {
    const auto t0 = std::chrono::steady_clock::now();
    // Cosine learning-rate decay over the run.
    const double lr =
        config.learning_rate * 0.5 * (1.0 + std::cos(M_PI * (epoch - 1) / config.epochs));
    for (auto& group : opt.param_groups())
      static_cast<torch::optim::AdamOptions&>(group.options()).lr(lr);
    for (std::size_t i = order.size(); i > 1; --i)
      std::swap(order[i - 1], order[rng.uniformInt(0, static_cast<int>(i) - 1)]);
    net->train();
    double loss_sum = 0.0;
    int loss_n = 0;
    for (std::size_t b = 0; b < order.size(); b += config.batch_size) {
      std::vector<TpmSample> augmented;
      std::vector<const TpmSample*> batch;
      augmented.reserve(config.batch_size);
      for (std::size_t i = b; i < std::min(order.size(), b + config.batch_size); ++i) {
        const TpmSample& s = train[order[i]];
        if (config.augment) {
          // Mirror first, then the turn (GCC's order of the former call arguments).
          const bool mirror = rng.bernoulli(0.5);
          const int quarter_turns = rng.uniformInt(0, 3);
          augmented.push_back(transformSample(s, quarter_turns, mirror));
        } else {
          augmented.push_back(s);
        }
      }
      std::vector<const EncodedMap*> inputs;
      for (const auto& s : augmented) {
        batch.push_back(&s);
        inputs.push_back(&s.input);
      }
      const auto x = inputTensor(inputs);
      const auto [y, m] = labelTensors(batch, scale);
      opt.zero_grad();
      auto loss = maskedMse(net->forward(x), y, m);
      loss.backward();
      opt.step();
      loss_sum += loss.item<double>();
      ++loss_n;
      if (config.max_batches > 0 && ++batches >= config.max_batches) break;
    }
    EpochLog e;
    e.epoch = epoch;
    e.train_loss = loss_sum / std::max(1, loss_n);
    // Validation loss and median error (no augmentation).
    net->eval();
    torch::NoGradGuard no_grad;
    double vloss = 0.0;
    int vn = 0;
    std::vector<double> errors;
    for (std::size_t b = 0; b < val.size(); b += 128) {
      std::vector<const TpmSample*> batch;
      std::vector<const EncodedMap*> inputs;
      for (std::size_t i = b; i < std::min(val.size(), b + 128); ++i) {
        batch.push_back(&val[i]);
        inputs.push_back(&val[i].input);
      }
      const auto [y, m] = labelTensors(batch, scale);
      const auto pred = net->forward(inputTensor(inputs));
      vloss += maskedMse(pred, y, m).item<double>();
      ++vn;
      const auto pa = pred.accessor<float, 3>();
      for (std::size_t i = 0; i < batch.size(); ++i) {
        for (int k = 0; k < core::kNumGoalCategories; ++k) {
          if (!batch[i]->present[k]) continue;
          const Eigen::Vector2f p(pa[i][k][0] * scale, pa[i][k][1] * scale);
          errors.push_back((p - batch[i]->target_offset_m[k]).norm());
        }
      }
    }
    e.val_loss = vn ? vloss / vn : 0.0;
    e.val_median_error_m = median(errors);
    e.seconds = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    log.push_back(e);
    if (on_epoch) on_epoch(e);
    if (config.max_batches > 0 && batches >= config.max_batches) break;
  }
  saveCheckpoint(net, input, checkpoint_path);
  return log;
}

struct TargetPredictor::Impl {
  TpmNet net{nullptr};
  TpmInputConfig input;
};

TargetPredictor::TargetPredictor(const std::string& path, int threads)
    : impl_(std::make_unique<Impl>()) {
  if (!std::filesystem::exists(path)) {
    throw core::InputError(path, "", "TPM checkpoint not found (train one with `sonar tpm train`)");
  }
  torch::set_num_threads(std::max(1, threads));
  torch::serialize::InputArchive archive;
  try {
    archive.load_from(path);
  } catch (const c10::Error&) {
    throw core::InputError(path, "", "not a readable TPM checkpoint (corrupt or truncated)");
  }
  torch::Tensor version, meta;
  try {
    archive.read("sonar_version", version);
    archive.read("sonar_input", meta);
  } catch (const c10::Error&) {
    throw core::InputError(path, "sonar_version", "not a SONAR TPM checkpoint");
  }
  if (version.numel() != 1 || version.item<std::int64_t>() != kCheckpointVersion) {
    throw core::InputError(path, "sonar_version", "unsupported checkpoint version");
  }
  if (meta.numel() != 3 || static_cast<int>(meta[0].item<double>()) != TpmInputConfig::channels()) {
    throw core::InputError(path, "sonar_input",
                           "checkpoint expects another number of map channels");
  }
  impl_->input =
      TpmInputConfig::fromFile(meta[1].item<double>(), meta[2].item<double>(), path, "sonar_input");
  impl_->net = TpmNet(TpmInputConfig::channels());
  // Loading replaces tensors wholesale, so compare every shape with a freshly built network.
  std::map<std::string, std::vector<int64_t>> expected;
  for (const auto& item : impl_->net->named_parameters())
    expected[item.key()] = item.value().sizes().vec();
  for (const auto& item : impl_->net->named_buffers())
    expected[item.key()] = item.value().sizes().vec();
  try {
    impl_->net->load(archive);
  } catch (const c10::Error&) {
    throw core::InputError(path, "weights", "checkpoint does not match the TPM network");
  }
  auto check = [&](const std::string& name, const torch::Tensor& t) {
    const auto it = expected.find(name);
    if (it == expected.end() || it->second != t.sizes().vec()) {
      throw core::InputError(path, "weights." + name, "checkpoint does not match the TPM network");
    }
  };
  for (const auto& item : impl_->net->named_parameters()) check(item.key(), item.value());
  for (const auto& item : impl_->net->named_buffers()) check(item.key(), item.value());
  impl_->net->eval();
  for (const auto& p : impl_->net->parameters()) {
    if (!torch::isfinite(p).all().item<bool>())
      throw core::InputError(path, "weights", "non-finite weights");
  }
}

TargetPredictor::~TargetPredictor() = default;
TargetPredictor::TargetPredictor(TargetPredictor&&) noexcept = default;
TargetPredictor& TargetPredictor::operator=(TargetPredictor&&) noexcept = default;

const TpmInputConfig& TargetPredictor::inputConfig() const { return impl_->input; }

std::vector<std::array<Eigen::Vector2d, core::kNumGoalCategories>> TargetPredictor::predictBatch(
    const std::vector<const EncodedMap*>& inputs) const {
  c10::InferenceMode inference;
  const auto pred = impl_->net->forward(inputTensor(inputs));
  const auto pa = pred.accessor<float, 3>();
  const double scale = impl_->input.halfExtentM();
  std::vector<std::array<Eigen::Vector2d, core::kNumGoalCategories>> out(inputs.size());
  for (std::size_t i = 0; i < inputs.size(); ++i) {
    for (int k = 0; k < core::kNumGoalCategories; ++k)
      out[i][k] = {pa[i][k][0] * scale, pa[i][k][1] * scale};
  }
  return out;
}

std::array<Eigen::Vector2d, core::kNumGoalCategories> TargetPredictor::predictOffsets(
    const EncodedMap& input) const {
  return predictBatch({&input}).front();
}

Eigen::Vector2d TargetPredictor::predictTarget(const mapping::FusionMaps& maps,
                                               const Eigen::Vector2d& agent_m, int category,
                                               const std::vector<std::uint8_t>* excluded) const {
  const EncodedMap input = encodeMaps(maps, agent_m, impl_->input, {excluded, category});
  return agent_m + predictOffsets(input)[category];
}

nlohmann::json evaluateTpm(
    const TargetPredictor& predictor, const std::vector<TpmSample>& samples,
    const std::array<Eigen::Vector2f, core::kNumGoalCategories>& train_mean) {
  const std::vector<std::string> methods = {"tpm", "agent_position", "nearest_frontier",
                                            "frontier_centroid", "train_mean_offset"};
  std::map<std::string, std::vector<double>> overall, seen, unseen;
  std::map<std::string, std::map<int, std::vector<double>>> per;
  for (std::size_t b = 0; b < samples.size(); b += 128) {
    std::vector<const EncodedMap*> inputs;
    for (std::size_t i = b; i < std::min(samples.size(), b + 128); ++i)
      inputs.push_back(&samples[i].input);
    const auto preds = predictor.predictBatch(inputs);
    for (std::size_t i = 0; i < preds.size(); ++i) {
      const TpmSample& s = samples[b + i];
      for (int k = 0; k < core::kNumGoalCategories; ++k) {
        if (!s.present[k]) continue;
        const Eigen::Vector2f truth = s.target_offset_m[k];
        const Eigen::Vector2f guesses[] = {
            preds[i][k].cast<float>(), Eigen::Vector2f::Zero(),
            s.has_frontier ? s.nearest_frontier_m : Eigen::Vector2f::Zero(),
            s.has_frontier ? s.frontier_centroid_m : Eigen::Vector2f::Zero(), train_mean[k]};
        // Is the category already in the agent's multi-object map (anywhere in the crop)?
        const int ch = 2 + k, n = s.input.size;
        const auto first = s.input.data.begin() + static_cast<long>(ch) * n * n;
        const bool in_map = std::any_of(first, first + n * n, [](std::uint8_t v) { return v > 0; });
        for (std::size_t m = 0; m < methods.size(); ++m) {
          const double e = (guesses[m] - truth).norm();
          overall[methods[m]].push_back(e);
          per[methods[m]][k].push_back(e);
          (in_map ? seen : unseen)[methods[m]].push_back(e);
        }
      }
    }
  }
  auto mean = [](const std::vector<double>& v) {
    return v.empty() ? 0.0 : std::accumulate(v.begin(), v.end(), 0.0) / v.size();
  };
  nlohmann::json j;
  j["samples"] = samples.size();
  j["targets"] = overall["tpm"].size();
  j["tpm_median_error_m"] = median(overall["tpm"]);
  j["tpm_mean_error_m"] = mean(overall["tpm"]);
  nlohmann::json baselines = nlohmann::json::object(), baseline_means = nlohmann::json::object();
  double best = std::numeric_limits<double>::infinity();
  std::string best_name;
  for (std::size_t m = 1; m < methods.size(); ++m) {
    const double med = median(overall[methods[m]]);
    baselines[methods[m]] = med;
    baseline_means[methods[m]] = mean(overall[methods[m]]);
    if (med < best) {
      best = med;
      best_name = methods[m];
    }
  }
  j["baselines"] = baselines;
  j["baselines_mean_error_m"] = baseline_means;
  j["best_baseline"] = best_name;
  j["best_baseline_median_error_m"] = best;
  j["ratio_to_best_baseline"] = best > 0 ? median(overall["tpm"]) / best : 0.0;
  nlohmann::json cats = nlohmann::json::object();
  for (int k = 0; k < core::kNumGoalCategories; ++k) {
    if (per["tpm"][k].empty()) continue;
    nlohmann::json c;
    c["targets"] = per["tpm"][k].size();
    for (const auto& name : methods) {
      c[name] = {{"median_m", median(per[name][k])}, {"mean_m", mean(per[name][k])}};
    }
    cats[core::goalCategories()[k]] = c;
  }
  j["per_category"] = cats;
  nlohmann::json split = nlohmann::json::object();
  for (const auto& [name, group] :
       {std::pair<std::string, std::map<std::string, std::vector<double>>*>{"category_in_map",
                                                                            &seen},
        {"category_not_in_map", &unseen}}) {
    nlohmann::json g;
    g["targets"] = (*group)["tpm"].size();
    for (const auto& m : methods) g[m + "_median_m"] = median((*group)[m]);
    split[name] = g;
  }
  j["by_map_evidence"] = split;
  return j;
}

}  // namespace sonar::prediction
