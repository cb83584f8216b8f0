// The only file that calls Embree (rtc*).

#include "sonar/sim/renderer.hpp"

#include <embree3/rtcore.h>

#include <algorithm>
#include <array>
#include <chrono>
#include <cmath>
#include <cstdint>
#include <cstring>
#include <stdexcept>
#include <string>
#include <thread>
#include <vector>

#include "sonar/sim/scene_mesh.hpp"

namespace sonar::sim {

namespace {

// Rays per packet: 16 consecutive pixels of a row (rtcIntersect16). AVX-512 traces 16 rays at
// once; Embree also takes 16-ray packets where that is missing, at the speed of two 8-ray ones.
// docs/performance.md has the measurements behind the width and the shape.
constexpr int kPacket = 16;
using RayHitPacket = RTCRayHit16;

/// Embree's lane masks for a row: every lane of a full packet, and the lanes of the last
/// packet that lie inside the image when the width is not a multiple of the packet.
struct PacketMasks {
  explicit PacketMasks(int width) : tail_lanes(width % kPacket == 0 ? kPacket : width % kPacket) {
    for (int i = 0; i < kPacket; ++i) {
      full[i] = -1;
      tail[i] = i < tail_lanes ? -1 : 0;
    }
  }
  /// The mask and the lanes inside the image of the packet starting at column col0.
  const int* mask(int col0, int width) const { return col0 + kPacket <= width ? full : tail; }
  int lanes(int col0, int width) const { return col0 + kPacket <= width ? kPacket : tail_lanes; }
  alignas(64) int full[kPacket];
  alignas(64) int tail[kPacket];
  int tail_lanes;
};

// Procedural pattern brightness at a world point: tiles with grout, planks with seams and
// alternating tone, a dark skirting band at the foot of walls.
float patternShade(SurfacePattern pattern, SurfaceKind kind, const Eigen::Vector3f& p) {
  switch (pattern) {
    case SurfacePattern::kPlain:
      return 1.0f;
    case SurfacePattern::kTiles: {
      const float tile = kind == SurfaceKind::kFloor ? 0.30f : 0.20f;
      const float u = kind == SurfaceKind::kFloor ? p.x() : p.x() + p.y();
      const float v = kind == SurfaceKind::kFloor ? p.y() : p.z();
      const float fu = u / tile - std::floor(u / tile), fv = v / tile - std::floor(v / tile);
      const bool grout = fu < 0.05f || fv < 0.05f;
      const bool alt =
          (static_cast<int>(std::floor(u / tile)) + static_cast<int>(std::floor(v / tile))) & 1;
      return grout ? 0.70f : (alt ? 0.95f : 1.05f);
    }
    case SurfacePattern::kPlanks: {
      const float width = 0.16f;
      const float v = p.y() / width;
      const int row = static_cast<int>(std::floor(v));
      const float fv = v - std::floor(v);
      const float offset = 0.37f * static_cast<float>(row & 3);
      const float u = (p.x() + offset) / 1.2f;
      const float fu = u - std::floor(u);
      if (fv < 0.06f || fu < 0.01f) return 0.72f;
      return 0.92f + 0.05f * static_cast<float>((row * 7) % 3);
    }
    case SurfacePattern::kSkirting:
      return p.z() < 0.09f ? 0.55f : 1.0f;
  }
  return 1.0f;
}

// Linear light to display (gamma 2.2) through a table: pow() per channel costs more than the ray.
constexpr int kGammaSteps = 4096;
const std::array<std::uint8_t, kGammaSteps + 1>& gammaTable() {
  static const auto kTable = [] {
    std::array<std::uint8_t, kGammaSteps + 1> t{};
    for (int i = 0; i <= kGammaSteps; ++i) {
      t[i] = static_cast<std::uint8_t>(
          std::lround(255.0 * std::pow(i / double(kGammaSteps), 1.0 / 2.2)));
    }
    return t;
  }();
  return kTable;
}

std::uint8_t toByte(float v) {
  return gammaTable()[static_cast<int>(std::clamp(v, 0.0f, 1.0f) * kGammaSteps + 0.5f)];
}

float toLinear(float srgb) { return std::pow(srgb, 2.2f); }

}  // namespace

struct Renderer::Impl {
  RendererConfig config;
  core::CameraIntrinsics k;
  SceneMesh mesh;
  std::vector<Eigen::Vector3f> linear_albedo;  // per surface
  RTCDevice device = nullptr;
  RTCScene scene = nullptr;
  std::vector<float> ray_x, ray_y;  // optical-frame ray offsets per column / row
  Eigen::Vector3f light;

  void renderRows(const core::Pose2& pose, double camera_z_m, RenderedFrame& f, int row_begin,
                  int row_step) const;
  /// Seconds Embree takes to trace rows row_begin, row_begin + row_step, ... (traversalSeconds).
  double traceRows(const core::Pose2& pose, int row_begin, int row_step) const;
};

Renderer::Renderer(const Scene& scene, const RendererConfig& config)
    : impl_(std::make_unique<Impl>()) {
  Impl& m = *impl_;
  m.config = config;
  m.k = core::CameraIntrinsics::fromConfig(config.camera);
  if (m.k.width < 1 || m.k.height < 1)
    throw std::invalid_argument("renderer: the image needs at least one pixel");
  m.mesh = buildSceneMesh(scene);
  for (const auto& s : m.mesh.surfaces) {
    m.linear_albedo.emplace_back(toLinear(s.albedo.x()), toLinear(s.albedo.y()),
                                 toLinear(s.albedo.z()));
  }
  m.light = config.light_direction.normalized().cast<float>();
  m.device = rtcNewDevice("threads=1");
  if (!m.device) throw std::runtime_error("renderer: Embree device creation failed");
  m.scene = rtcNewScene(m.device);
  rtcSetSceneBuildQuality(m.scene, RTC_BUILD_QUALITY_HIGH);
  RTCGeometry geom = rtcNewGeometry(m.device, RTC_GEOMETRY_TYPE_TRIANGLE);
  auto* vertices = static_cast<float*>(rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_VERTEX, 0,
                                                               RTC_FORMAT_FLOAT3, 3 * sizeof(float),
                                                               m.mesh.vertices.size()));
  for (std::size_t i = 0; i < m.mesh.vertices.size(); ++i) {
    vertices[3 * i + 0] = m.mesh.vertices[i].x();
    vertices[3 * i + 1] = m.mesh.vertices[i].y();
    vertices[3 * i + 2] = m.mesh.vertices[i].z();
  }
  auto* indices = static_cast<unsigned*>(
      rtcSetNewGeometryBuffer(geom, RTC_BUFFER_TYPE_INDEX, 0, RTC_FORMAT_UINT3,
                              3 * sizeof(unsigned), m.mesh.triangles.size()));
  for (std::size_t i = 0; i < m.mesh.triangles.size(); ++i) {
    for (int c = 0; c < 3; ++c) indices[3 * i + c] = m.mesh.triangles[i][c];
  }
  rtcCommitGeometry(geom);
  rtcAttachGeometry(m.scene, geom);
  rtcReleaseGeometry(geom);
  rtcCommitScene(m.scene);

  // Up to the last packet's end: lanes past the image trace nothing but are given a ray.
  const int padded = (m.k.width + kPacket - 1) / kPacket * kPacket;
  for (int c = 0; c < padded; ++c)
    m.ray_x.push_back(static_cast<float>((c + 0.5 - m.k.cx) / m.k.fx));
  for (int r = 0; r < m.k.height; ++r)
    m.ray_y.push_back(static_cast<float>((r + 0.5 - m.k.cy) / m.k.fy));
}

Renderer::~Renderer() {
  if (impl_) {
    if (impl_->scene) rtcReleaseScene(impl_->scene);
    if (impl_->device) rtcReleaseDevice(impl_->device);
  }
}

const core::CameraIntrinsics& Renderer::intrinsics() const { return impl_->k; }
const RendererConfig& Renderer::config() const { return impl_->config; }
std::size_t Renderer::triangleCount() const { return impl_->mesh.triangles.size(); }

namespace {

/// The bits of a float: two normals are the same only when every bit is.
std::uint32_t bitsOf(float v) {
  std::uint32_t b;
  std::memcpy(&b, &v, sizeof b);
  return b;
}

/// The camera in the world at a pose: forward along the heading, right, and the optical
/// centre; it looks level.
struct CameraAxes {
  CameraAxes(const core::Pose2& pose, double height_m) {
    const float cy = static_cast<float>(std::cos(pose.yaw_rad)),
                sy = static_cast<float>(std::sin(pose.yaw_rad));
    forward = {cy, sy, 0.0f};
    right = {sy, -cy, 0.0f};
    origin = {static_cast<float>(pose.position_m.x()), static_cast<float>(pose.position_m.y()),
              static_cast<float>(height_m)};
  }
  Eigen::Vector3f forward, right, origin;
};

/// Sets the packet's fields that render() never changes between packets. Embree writes only
/// tfar and the hit, so these stay.
void setConstantRayFields(RayHitPacket& rh, const Eigen::Vector3f& origin) {
  for (int i = 0; i < kPacket; ++i) {
    rh.ray.org_x[i] = origin.x();
    rh.ray.org_y[i] = origin.y();
    rh.ray.org_z[i] = origin.z();
    rh.ray.tnear[i] = 0.0f;
    rh.ray.time[i] = 0.0f;
    rh.ray.mask[i] = 0xFFFFFFFFu;
    rh.ray.id[i] = 0;
    rh.ray.flags[i] = 0;
  }
}

/// Sets what changes between packets: the directions of the rays through pixels
/// col0 .. col0 + kPacket - 1 of the row of yd, and the fields Embree writes.
inline void setPacketRays(RayHitPacket& rh, const Eigen::Vector3f& forward,
                          const Eigen::Vector3f& right, float yd, const float* ray_x) {
  for (int i = 0; i < kPacket; ++i) {
    // Forward component 1, so the hit distance t is the planar depth.
    const Eigen::Vector3f d = forward + ray_x[i] * right - yd * Eigen::Vector3f::UnitZ();
    rh.ray.dir_x[i] = d.x();
    rh.ray.dir_y[i] = d.y();
    rh.ray.dir_z[i] = d.z();
    rh.ray.tfar[i] = std::numeric_limits<float>::infinity();
    rh.hit.geomID[i] = RTC_INVALID_GEOMETRY_ID;
    rh.hit.instID[0][i] = RTC_INVALID_GEOMETRY_ID;
  }
}

}  // namespace

void Renderer::Impl::renderRows(const core::Pose2& pose, double camera_z_m, RenderedFrame& f,
                                int row_begin, int row_step) const {
  const CameraAxes axes(pose, camera_z_m);
  const Eigen::Vector3f &forward = axes.forward, &right = axes.right, &origin = axes.origin;
  const float min_d = static_cast<float>(config.camera.min_depth_m);
  const float max_d = static_cast<float>(config.camera.max_depth_m);
  const float ambient = static_cast<float>(config.ambient);
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const PacketMasks masks(k.width);
  alignas(64) RayHitPacket rh;
  setConstantRayFields(rh, origin);
  const int width = k.width;
  // Raw pointers: the RGB image's byte stores may alias anything, so members read through `f`
  // or `this` would be reloaded after every pixel.
  float* const depth = f.depth.data.data();
  std::int32_t* const object_id = f.ground_truth.object_id.data.data();
  std::int32_t* const object_label = f.ground_truth.object_label.data.data();
  std::int32_t* const room_id = f.ground_truth.room_id.data.data();
  std::int32_t* const room_type = f.ground_truth.room_type.data.data();
  std::uint8_t* const rgb = f.rgb.data.data();
  const Surface* const surfaces = mesh.surfaces.data();
  const std::uint32_t* const triangle_surface = mesh.triangle_surface.data();
  const Eigen::Vector3f* const albedo = linear_albedo.data();
  const Eigen::Vector3f to_light = light;
  const bool shade = config.rgb;
  // Neighbouring pixels mostly see the same triangle, whose geometric normal Embree reports
  // with the same bits each time: its unit normal and both sides' Lambert terms are kept
  // from the last such pixel (the same arithmetic, done once).
  struct {
    std::uint32_t ng[3] = {0, 0, 0};
    bool set = false;
    Eigen::Vector3f n = Eigen::Vector3f::Zero();
    float lambert_front = 0.0f, lambert_back = 0.0f;
  } last;
  // The colour is a function of the surface (its albedo) and the brightness: kept for the last
  // pair, which neighbouring pixels share unless a pattern's seam or tone changes.
  struct {
    std::uint32_t surface = std::numeric_limits<std::uint32_t>::max(), brightness = 0;
    std::uint8_t rgb[3] = {0, 0, 0};
  } colour;
  for (int row = row_begin; row < k.height; row += row_step) {
    const float yd = ray_y[row];
    for (int col0 = 0; col0 < width; col0 += kPacket) {
      setPacketRays(rh, forward, right, yd, ray_x.data() + col0);
      rtcIntersect16(masks.mask(col0, width), scene, &context, &rh);
      const int lanes = masks.lanes(col0, width);
      for (int i = 0; i < lanes; ++i) {
        const int col = col0 + i;
        const std::size_t px = static_cast<std::size_t>(row) * width + col;
        if (rh.hit.geomID[i] == RTC_INVALID_GEOMETRY_ID) {
          depth[px] = max_d;
          object_id[px] = -1;
          object_label[px] = -1;
          room_id[px] = -1;
          room_type[px] = -1;
          if (shade) std::memset(rgb + 3 * px, 0, 3);
          continue;
        }
        const float t = rh.ray.tfar[i];
        depth[px] = std::clamp(t, min_d, max_d);
        const std::uint32_t surface = triangle_surface[rh.hit.primID[i]];
        const Surface& s = surfaces[surface];
        const bool is_object = s.kind == SurfaceKind::kObject;
        object_id[px] = is_object ? s.object_id : -1;
        object_label[px] = is_object ? s.label : -1;
        room_id[px] = is_object ? -1 : s.room_id;
        room_type[px] = is_object ? -1 : s.room_type;
        if (!shade) continue;
        const std::uint32_t ng[3] = {bitsOf(rh.hit.Ng_x[i]), bitsOf(rh.hit.Ng_y[i]),
                                     bitsOf(rh.hit.Ng_z[i])};
        if (!last.set || ng[0] != last.ng[0] || ng[1] != last.ng[1] || ng[2] != last.ng[2]) {
          Eigen::Vector3f n(rh.hit.Ng_x[i], rh.hit.Ng_y[i], rh.hit.Ng_z[i]);
          n.normalize();
          const Eigen::Vector3f back = -n;
          last = {{ng[0], ng[1], ng[2]},
                  true,
                  n,
                  ambient + (1.0f - ambient) * std::max(0.0f, n.dot(to_light)),
                  ambient + (1.0f - ambient) * std::max(0.0f, back.dot(to_light))};
        }
        const Eigen::Vector3f dir(rh.ray.dir_x[i], rh.ray.dir_y[i], rh.ray.dir_z[i]);
        // Shade the side facing the camera.
        const float lambert = last.n.dot(dir) > 0.0f ? last.lambert_back : last.lambert_front;
        const Eigen::Vector3f p = origin + t * dir;
        const float brightness = lambert * patternShade(s.pattern, s.kind, p);
        if (surface != colour.surface || bitsOf(brightness) != colour.brightness) {
          const Eigen::Vector3f& a = albedo[surface];
          colour = {
              surface,
              bitsOf(brightness),
              {toByte(a.x() * brightness), toByte(a.y() * brightness), toByte(a.z() * brightness)}};
        }
        std::memcpy(rgb + 3 * px, colour.rgb, 3);
      }
    }
  }
}

double Renderer::Impl::traceRows(const core::Pose2& pose, int row_begin, int row_step) const {
  // The rays, packets and context of renderRows, set up one row ahead of its clock.
  const CameraAxes axes(pose, config.camera.height_m);
  const Eigen::Vector3f &forward = axes.forward, &right = axes.right, &origin = axes.origin;
  RTCIntersectContext context;
  rtcInitIntersectContext(&context);
  context.flags = RTC_INTERSECT_CONTEXT_FLAG_COHERENT;
  const PacketMasks masks(k.width);
  const int packets = (k.width + kPacket - 1) / kPacket;
  std::vector<RayHitPacket> row_packets(static_cast<std::size_t>(packets));
  for (RayHitPacket& rh : row_packets) setConstantRayFields(rh, origin);
  double seconds = 0.0;
  for (int row = row_begin; row < k.height; row += row_step) {
    const float yd = ray_y[row];
    for (int p = 0; p < packets; ++p)
      setPacketRays(row_packets[p], forward, right, yd, ray_x.data() + p * kPacket);
    const auto t0 = std::chrono::steady_clock::now();
    for (int p = 0; p < packets; ++p)
      rtcIntersect16(masks.mask(p * kPacket, k.width), scene, &context, &row_packets[p]);
    seconds += std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
  }
  return seconds;
}

double Renderer::traversalSeconds(const core::Pose2& pose, int threads) const {
  const Impl& m = *impl_;
  const int n = std::max(1, threads > 0 ? threads : m.config.threads);
  std::vector<double> seconds(static_cast<std::size_t>(n), 0.0);
  std::vector<std::thread> workers;
  for (int t = 1; t < n; ++t)
    workers.emplace_back([&, t] { seconds[t] = m.traceRows(pose, t, n); });
  seconds[0] = m.traceRows(pose, 0, n);
  for (auto& worker : workers) worker.join();
  return *std::max_element(seconds.begin(), seconds.end());
}

void Renderer::render(const core::Pose2& pose, RenderedFrame& frame, int threads,
                      double floor_z_m) const {
  const Impl& m = *impl_;
  const int w = m.k.width, h = m.k.height;
  if (!m.config.rgb) {
    frame.rgb = {};
  } else if (frame.rgb.width != w || frame.rgb.height != h) {
    frame.rgb = core::ImageRgb8(w, h, 3);
  }
  if (frame.depth.width != w || frame.depth.height != h) {
    frame.depth = core::ImageF32(w, h, 1);
    frame.ground_truth.object_id = core::ImageI32(w, h, 1);
    frame.ground_truth.object_label = core::ImageI32(w, h, 1);
    frame.ground_truth.room_id = core::ImageI32(w, h, 1);
    frame.ground_truth.room_type = core::ImageI32(w, h, 1);
  }
  const int n = std::max(1, threads > 0 ? threads : m.config.threads);
  const double z = floor_z_m + m.config.camera.height_m;
  if (n == 1) {
    m.renderRows(pose, z, frame, 0, 1);
    return;
  }
  // Interleaved rows balance the load (floors are cheaper than cluttered rows).
  std::vector<std::thread> workers;
  for (int t = 1; t < n; ++t) workers.emplace_back([&, t] { m.renderRows(pose, z, frame, t, n); });
  m.renderRows(pose, z, frame, 0, n);
  for (auto& worker : workers) worker.join();
}

core::Observation observationFromFrame(const RenderedFrame& frame, int step) {
  core::Observation obs;
  obs.rgb = frame.rgb;
  obs.depth = frame.depth;
  obs.ground_truth = frame.ground_truth;
  obs.step = step;
  return obs;
}

RenderedFrame Renderer::render(const core::Pose2& pose) const {
  RenderedFrame frame;
  render(pose, frame);
  return frame;
}

}  // namespace sonar::sim
