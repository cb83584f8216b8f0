#include "sonar/prediction/map_encoding.hpp"

#include <algorithm>
#include <cmath>
#include <cstring>
#include <fstream>
#include <limits>
#include <sstream>

#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"

namespace sonar::prediction {

bool TpmInputConfig::validCrop(double cells) {
  return cells >= 16 && cells <= 256 && cells == std::floor(cells) &&
         static_cast<int>(cells) % 8 == 0;
}

TpmInputConfig TpmInputConfig::fromFile(double crop_cells, double cell_size_m,
                                        const std::string& file, const std::string& prefix) {
  if (!validCrop(crop_cells)) throw core::InputError(file, prefix + ".crop_cells", kCropRule);
  if (!(cell_size_m > 0.0 && cell_size_m <= 10.0))
    throw core::InputError(file, prefix + ".cell_size_m", "expected a size in (0, 10] m");
  TpmInputConfig input;
  input.crop_cells = static_cast<int>(crop_cells);
  input.cell_size_m = cell_size_m;
  return input;
}

EncodedMap encodeMaps(const mapping::FusionMaps& maps, const Eigen::Vector2d& agent_m,
                      const TpmInputConfig& config, const LabelExclusion& excluded) {
  const int n = config.crop_cells, channels = TpmInputConfig::channels();
  const int n_labels = static_cast<int>(core::objectLabels().size());
  EncodedMap out;
  out.channels = channels;
  out.size = n;
  out.data.assign(static_cast<std::size_t>(channels) * n * n, 0);
  const auto& g = maps.geometry;
  const int k = std::max(1, static_cast<int>(std::lround(config.cell_size_m / g.resolution())));
  // Fine cell of the crop's lower-left corner.
  const core::CellIndex centre = g.index(agent_m);
  const int r0 = centre.row - n * k / 2, c0 = centre.col - n * k / 2;
  std::vector<float> best(n_labels);
  auto put = [&](int ch, int r, int c, float v) {
    out.data[(static_cast<std::size_t>(ch) * n + r) * n + c] =
        static_cast<std::uint8_t>(std::lround(std::clamp(v, 0.0f, 1.0f) * 255.0f));
  };
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c) {
      int occ = 0, exp = 0, total = 0;
      std::fill(best.begin(), best.end(), 0.0f);
      for (int fr = r0 + r * k; fr < r0 + (r + 1) * k; ++fr) {
        for (int fc = c0 + c * k; fc < c0 + (c + 1) * k; ++fc) {
          if (fr < 0 || fc < 0 || fr >= g.rows() || fc >= g.cols()) continue;
          ++total;
          occ += maps.obstacle(fr, fc);
          exp += maps.explored(fr, fc) | maps.obstacle(fr, fc);
          const int l = maps.multi_label(fr, fc);
          if (l == excluded.label && excluded.cells != nullptr &&
              (*excluded.cells)[g.linear({fr, fc})] != 0)
            continue;
          if (l >= 0 && l < n_labels)
            best[l] = std::max(best[l], maps.checkedMultiConfidence(fr, fc));
        }
      }
      if (total == 0) continue;
      put(0, r, c, static_cast<float>(occ) / total);
      put(1, r, c, static_cast<float>(exp) / total);
      for (int l = 0; l < n_labels; ++l) {
        if (best[l] > 0.0f) put(2 + l, r, c, best[l]);
      }
    }
  }
  put(channels - 1, n / 2, n / 2, 1.0f);
  return out;
}

namespace {
constexpr char kMagic[8] = {'S', 'O', 'N', 'A', 'R', 'T', 'P', 'M'};
constexpr std::uint32_t kVersion = 1;

template <typename T>
void put(std::ostream& out, const T& v) {
  out.write(reinterpret_cast<const char*>(&v), sizeof(T));
}
template <typename T>
void get(std::istream& in, T& v, const std::string& path, const char* what) {
  in.read(reinterpret_cast<char*>(&v), sizeof(T));
  if (!in) throw core::InputError(path, what, "file is truncated");
}
}  // namespace

void writeSamples(const std::vector<TpmSample>& samples, const TpmInputConfig& config,
                  const std::string& path) {
  std::ostringstream out(std::ios::binary);
  out.write(kMagic, 8);
  put(out, kVersion);
  put(out, static_cast<std::uint32_t>(TpmInputConfig::channels()));
  put(out, static_cast<std::uint32_t>(config.crop_cells));
  put(out, config.cell_size_m);
  put(out, static_cast<std::uint64_t>(samples.size()));
  for (const auto& s : samples) {
    out.write(reinterpret_cast<const char*>(s.input.data.data()),
              static_cast<std::streamsize>(s.input.data.size()));
    for (const auto& o : s.target_offset_m) {
      put(out, o.x());
      put(out, o.y());
    }
    out.write(reinterpret_cast<const char*>(s.present.data()), s.present.size());
    put(out, s.nearest_frontier_m.x());
    put(out, s.nearest_frontier_m.y());
    put(out, s.frontier_centroid_m.x());
    put(out, s.frontier_centroid_m.y());
    put(out, s.has_frontier);
    put(out, s.house_seed);
  }
  core::writeFileAtomic(path, out.str());
}

namespace {

struct SampleHeader {
  TpmInputConfig input;
  std::uint32_t channels = 0;
  std::uint64_t count = 0;
};

SampleHeader readHeader(std::ifstream& in, const std::string& path) {
  if (!in) throw core::InputError(path, "", "cannot open file");
  char magic[8];
  in.read(magic, 8);
  if (!in || std::memcmp(magic, kMagic, 8) != 0)
    throw core::InputError(path, "header", "not a TPM sample file");
  std::uint32_t version = 0, size = 0;
  SampleHeader h;
  get(in, version, path, "header");
  if (version != kVersion) throw core::InputError(path, "header.version", "unsupported version");
  get(in, h.channels, path, "header");
  get(in, size, path, "header");
  get(in, h.input.cell_size_m, path, "header");
  get(in, h.count, path, "header");
  if (h.channels != static_cast<std::uint32_t>(TpmInputConfig::channels()))
    throw core::InputError(path, "header.channels",
                           "expected " + std::to_string(TpmInputConfig::channels()));
  h.input = TpmInputConfig::fromFile(size, h.input.cell_size_m, path, "header");
  // The count must fit in what follows the header: no allocation on a corrupt count.
  const std::uint64_t record = static_cast<std::uint64_t>(h.channels) * size * size +
                               core::kNumGoalCategories * (2 * sizeof(float) + 1) +
                               4 * sizeof(float) + 1 + sizeof(std::uint32_t);
  const auto here = in.tellg();
  in.seekg(0, std::ios::end);
  const auto end = in.tellg();
  in.seekg(here);
  if (here < 0 || end < here || h.count > static_cast<std::uint64_t>(end - here) / record)
    throw core::InputError(
        path, "header.count",
        std::to_string(h.count) + " samples do not fit in the file (truncated?)");
  return h;
}

}  // namespace

TpmInputConfig readSampleInput(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  return readHeader(in, path).input;
}

std::vector<TpmSample> readSamples(const std::string& path, const TpmInputConfig& expected) {
  std::ifstream in(path, std::ios::binary);
  const SampleHeader h = readHeader(in, path);
  const std::uint32_t channels = h.channels;
  const std::uint32_t size = static_cast<std::uint32_t>(h.input.crop_cells);
  const std::uint64_t count = h.count;
  // readHeader checked the channels; the crop and cell size must be the ones asked for.
  if (h.input.crop_cells != expected.crop_cells ||
      std::abs(h.input.cell_size_m - expected.cell_size_m) > 1e-9) {
    throw core::InputError(path, "header", "made for another input encoding (crop or cell size)");
  }
  std::vector<TpmSample> samples(count);
  for (auto& s : samples) {
    s.input.channels = static_cast<int>(channels);
    s.input.size = static_cast<int>(size);
    s.input.data.resize(static_cast<std::size_t>(channels) * size * size);
    in.read(reinterpret_cast<char*>(s.input.data.data()),
            static_cast<std::streamsize>(s.input.data.size()));
    if (!in) throw core::InputError(path, "samples", "file is truncated");
    for (auto& o : s.target_offset_m) {
      get(in, o.x(), path, "samples");
      get(in, o.y(), path, "samples");
      if (!o.allFinite())
        throw core::InputError(path, "samples", "a target offset is not a finite number");
    }
    in.read(reinterpret_cast<char*>(s.present.data()), s.present.size());
    get(in, s.nearest_frontier_m.x(), path, "samples");
    get(in, s.nearest_frontier_m.y(), path, "samples");
    get(in, s.frontier_centroid_m.x(), path, "samples");
    get(in, s.frontier_centroid_m.y(), path, "samples");
    get(in, s.has_frontier, path, "samples");
    get(in, s.house_seed, path, "samples");
  }
  return samples;
}

TpmSample transformSample(const TpmSample& s, int quarter_turns, bool mirror) {
  // The symmetry acts on vectors (x, y): rotate by k·90° counter-clockwise, then mirror x.
  auto apply = [&](Eigen::Vector2f v) {
    for (int i = 0; i < ((quarter_turns % 4) + 4) % 4; ++i) v = Eigen::Vector2f(-v.y(), v.x());
    if (mirror) v.x() = -v.x();
    return v;
  };
  TpmSample out = s;
  for (auto& o : out.target_offset_m) o = apply(o);
  out.nearest_frontier_m = apply(s.nearest_frontier_m);
  out.frontier_centroid_m = apply(s.frontier_centroid_m);
  const int n = s.input.size;
  const float half = 0.5f * (n - 1);
  // Output cell at p' takes the input at p with apply(p) = p'; enumerate p and scatter.
  for (int ch = 0; ch < s.input.channels; ++ch) {
    for (int r = 0; r < n; ++r) {
      for (int c = 0; c < n; ++c) {
        const Eigen::Vector2f q = apply(Eigen::Vector2f(c - half, r - half));
        const int rc = static_cast<int>(std::lround(q.x() + half)),
                  rr = static_cast<int>(std::lround(q.y() + half));
        out.input.data[(static_cast<std::size_t>(ch) * n + rr) * n + rc] =
            s.input.data[(static_cast<std::size_t>(ch) * n + r) * n + c];
      }
    }
  }
  // The agent marker stays at the centre cell (n even: the centre is a 2x2 block's corner).
  const int agent = s.input.channels - 1;
  for (int r = 0; r < n; ++r) {
    for (int c = 0; c < n; ++c)
      out.input.data[(static_cast<std::size_t>(agent) * n + r) * n + c] = 0;
  }
  out.input.data[(static_cast<std::size_t>(agent) * n + n / 2) * n + n / 2] = 255;
  return out;
}

mapping::FusionMaps::FloatLayer distanceMap(const core::GridGeometry& g,
                                            const std::vector<Eigen::Vector2d>& points,
                                            const core::CellIndex& lo, const core::CellIndex& hi) {
  mapping::FusionMaps::FloatLayer d = mapping::FusionMaps::FloatLayer::Constant(
      g.rows(), g.cols(), std::numeric_limits<float>::infinity());
  for (int r = std::max(0, lo.row); r <= std::min(g.rows() - 1, hi.row); ++r) {
    for (int c = std::max(0, lo.col); c <= std::min(g.cols() - 1, hi.col); ++c) {
      const Eigen::Vector2d p = g.position({r, c});
      double best = std::numeric_limits<double>::infinity();
      for (const auto& q : points) best = std::min(best, (p - q).norm());
      d(r, c) = static_cast<float>(best);
    }
  }
  return d;
}

}  // namespace sonar::prediction
