#include "sonar/sim/topdown.hpp"

#include <cmath>
#include <map>
#include <vector>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include "sonar/core/error.hpp"
#include "sonar/core/json_reader.hpp"

namespace sonar::sim {

cv::Scalar roomTypeColor(RoomType type) {
  switch (type) {  // BGR pastels
    case RoomType::kBedroom:
      return {230, 200, 190};
    case RoomType::kBathroom:
      return {235, 225, 160};
    case RoomType::kKitchen:
      return {170, 220, 245};
    case RoomType::kLivingRoom:
      return {180, 230, 190};
    case RoomType::kDiningRoom:
      return {160, 200, 235};
    case RoomType::kOffice:
      return {215, 195, 225};
    case RoomType::kHallway:
      return {215, 215, 215};
    case RoomType::kLaundry:
      return {225, 235, 200};
    case RoomType::kGym:
      return {190, 190, 240};
    case RoomType::kCloset:
      return {200, 215, 225};
    case RoomType::kEntryway:
      return {200, 225, 225};
    case RoomType::kFamilyRoom:
      return {170, 215, 170};
    case RoomType::kToilet:
      return {240, 215, 150};
    case RoomType::kUtility:
      return {205, 205, 195};
    case RoomType::kGarage:
      return {185, 185, 185};
    case RoomType::kPorch:
      return {175, 235, 225};
    case RoomType::kRecRoom:
      return {225, 185, 215};
    case RoomType::kLibrary:
      return {160, 185, 215};
  }
  return {255, 255, 255};
}

namespace {

struct Canvas {
  Eigen::Vector2d lo, hi;
  double scale;
  cv::Point px(const Eigen::Vector2d& p) const {
    return {static_cast<int>(std::lround((p.x() - lo.x()) * scale)),
            static_cast<int>(std::lround((hi.y() - p.y()) * scale))};
  }
};

void fillBox(cv::Mat& img, const Canvas& cv_, const core::OrientedBox& box, const cv::Scalar& fill,
             const cv::Scalar& outline) {
  std::vector<cv::Point> pts;
  for (const auto& c : box.footprint()) pts.push_back(cv_.px(c));
  cv::fillConvexPoly(img, pts, fill, cv::LINE_AA);
  cv::polylines(img, pts, true, outline, 1, cv::LINE_AA);
}

void centeredText(cv::Mat& img, const std::string& text, cv::Point at, double scale,
                  const cv::Scalar& color, int thickness) {
  int baseline = 0;
  const cv::Size size =
      cv::getTextSize(text, cv::FONT_HERSHEY_SIMPLEX, scale, thickness, &baseline);
  const cv::Point origin(at.x - size.width / 2, at.y + size.height / 2);
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, {255, 255, 255}, thickness + 2,
              cv::LINE_AA);
  cv::putText(img, text, origin, cv::FONT_HERSHEY_SIMPLEX, scale, color, thickness, cv::LINE_AA);
}

}  // namespace

cv::Mat drawTopdown(const Scene& scene, const NavGrid& grid, const TopdownConfig& config) {
  auto [lo, hi] = scene.bounds();
  lo -= Eigen::Vector2d::Constant(config.margin_m);
  hi += Eigen::Vector2d::Constant(config.margin_m);
  const Canvas canvas{lo, hi, config.pixels_per_m};
  const int width = static_cast<int>(std::ceil((hi.x() - lo.x()) * canvas.scale));
  const int height = static_cast<int>(std::ceil((hi.y() - lo.y()) * canvas.scale));
  cv::Mat img(height, width, CV_8UC3, cv::Scalar(250, 250, 250));
  // With config.floor set, what belongs to another floor is left out.
  std::map<int, int> floor_of_room;
  for (const auto& room : scene.rooms) floor_of_room[room.id] = room.floor;
  const auto shown = [&](int room_id) {
    if (config.floor < 0) return true;
    const auto it = floor_of_room.find(room_id);
    return it != floor_of_room.end() && it->second == config.floor;
  };

  for (const auto& room : scene.rooms) {
    if (!shown(room.id)) continue;
    std::vector<cv::Point> pts;
    for (const auto& p : room.polygon) pts.push_back(canvas.px(p));
    cv::fillPoly(img, std::vector<std::vector<cv::Point>>{pts}, roomTypeColor(room.type),
                 cv::LINE_AA);
  }
  // Floor the body cannot stand on, shaded darker: what is left bright is navigable.
  const auto& g = grid.geometry;
  const double half = 0.5 * g.resolution();
  for (int r = 0; r < g.rows(); ++r) {
    for (int c = 0; c < g.cols(); ++c) {
      if (grid.room(r, c) < 0 || grid.inMainComponent({r, c})) continue;
      const Eigen::Vector2d p = g.position({r, c});
      const cv::Rect rect(canvas.px({p.x() - half, p.y() + half}),
                          canvas.px({p.x() + half, p.y() - half}));
      cv::Mat roi = img(rect & cv::Rect(0, 0, width, height));
      roi.convertTo(roi, -1, 0.82, 0.0);
    }
  }
  // Objects: floor furniture first, things on top of it after.
  for (int pass = 0; pass < 2; ++pass) {
    for (const auto& o : scene.objects) {
      if ((o.support_id >= 0) != (pass == 1) || !shown(o.room_id)) continue;
      const cv::Scalar fill(o.color[2], o.color[1], o.color[0]);
      for (const auto& part : o.parts) fillBox(img, canvas, o.partBox(part), fill, {60, 60, 60});
    }
  }
  const auto all_pieces = sceneWallPieces(scene);
  for (std::size_t w = 0; w < scene.walls.size(); ++w) {
    const Wall& wall = scene.walls[w];
    if (!shown(wall.rooms[0] >= 0 ? wall.rooms[0] : wall.rooms[1])) continue;
    for (const auto& piece : all_pieces[w]) {
      // Pieces that reach the floor draw as wall; those above openings are omitted so
      // door gaps show, and pieces below windows are drawn light blue.
      if (piece.zMin() > 0.01) continue;
      const bool under_window = piece.zMax() < wall.height - 1e-6;
      fillBox(img, canvas, piece, under_window ? cv::Scalar(230, 180, 120) : cv::Scalar(50, 50, 50),
              under_window ? cv::Scalar(160, 110, 60) : cv::Scalar(30, 30, 30));
    }
  }
  // Flights that leave this floor (bottom here) or reach it, hatched across their treads.
  for (const Stair& stair : scene.stairs) {
    if (config.floor >= 0 && stair.floor != config.floor && stair.floor + 1 != config.floor)
      continue;
    std::vector<cv::Point> pts;
    for (const auto& p : stairFootprint(stair)) pts.push_back(canvas.px(p));
    cv::polylines(img, pts, true, {40, 40, 40}, 2, cv::LINE_AA);
    const Eigen::Vector2d along = (stair.top - stair.bottom).normalized();
    const Eigen::Vector2d across(-along.y(), along.x());
    for (int k = 1; k < stair.steps; ++k) {
      const Eigen::Vector2d c = stair.bottom + stair.run() * k / stair.steps * along;
      cv::line(img, canvas.px(c - 0.5 * stair.width_m * across),
               canvas.px(c + 0.5 * stair.width_m * across), {90, 90, 90}, 1, cv::LINE_AA);
    }
    cv::arrowedLine(img, canvas.px(stair.bottom), canvas.px(stair.top), {20, 20, 160}, 2,
                    cv::LINE_AA, 0, 0.08);
  }
  if (config.labels) {
    for (const auto& o : scene.objects) {
      if (o.category == "window" || o.category == "door" || !shown(o.room_id)) continue;
      centeredText(img, o.category, canvas.px(o.position.head<2>()), 0.33, {40, 40, 40}, 1);
    }
    for (const auto& room : scene.rooms) {
      if (!shown(room.id)) continue;
      // Room labels sit in the room's top-left corner, clear of the furniture labels.
      Eigen::Vector2d top_left(room.polygon.front().x(), room.polygon.front().y());
      for (const auto& p : room.polygon) {
        top_left.x() = std::min(top_left.x(), p.x());
        top_left.y() = std::max(top_left.y(), p.y());
      }
      const std::string label =
          std::string(roomTypeName(room.type)) + " #" + std::to_string(room.id);
      const cv::Point at = canvas.px(top_left) + cv::Point(10, 22);
      cv::putText(img, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, {255, 255, 255}, 3, cv::LINE_AA);
      cv::putText(img, label, at, cv::FONT_HERSHEY_SIMPLEX, 0.5, {20, 20, 120}, 1, cv::LINE_AA);
    }
  }
  // 1 m scale bar and caption.
  const cv::Point bar0(10, height - 12);
  cv::line(img, bar0, bar0 + cv::Point(static_cast<int>(canvas.scale), 0), {0, 0, 0}, 3);
  const std::string caption =
      "1 m   " + scene.name + (config.floor >= 0 ? "   floor " + std::to_string(config.floor) : "");
  cv::putText(img, caption, bar0 + cv::Point(0, -6), cv::FONT_HERSHEY_SIMPLEX, 0.45, {0, 0, 0}, 1,
              cv::LINE_AA);
  return img;
}

void writePng(const cv::Mat& image, const std::string& path) {
  std::vector<unsigned char> bytes;
  if (!cv::imencode(".png", image, bytes)) throw core::InputError(path, "", "PNG encoding failed");
  core::writeFileAtomic(path, std::string(bytes.begin(), bytes.end()));
}

cv::Point topdownPixel(const Scene& scene, const TopdownConfig& config,
                       const Eigen::Vector2d& p_world) {
  auto [lo, hi] = scene.bounds();
  lo -= Eigen::Vector2d::Constant(config.margin_m);
  hi += Eigen::Vector2d::Constant(config.margin_m);
  return Canvas{lo, hi, config.pixels_per_m}.px(p_world);
}

void drawTrajectory(cv::Mat& image, const Scene& scene, const TopdownConfig& config,
                    const std::vector<Eigen::Vector2d>& trail, bool success) {
  if (trail.empty()) return;
  const std::size_t n = trail.size();
  for (std::size_t i = 1; i < n; ++i) {
    const double t = static_cast<double>(i) / static_cast<double>(n);
    const cv::Scalar colour(255.0 * (1.0 - t), 40.0, 255.0 * t);  // BGR: blue -> red
    cv::line(image, topdownPixel(scene, config, trail[i - 1]),
             topdownPixel(scene, config, trail[i]), colour, 3, cv::LINE_AA);
  }
  cv::circle(image, topdownPixel(scene, config, trail.front()), 9, {255, 40, 0}, 3, cv::LINE_AA);
  cv::circle(image, topdownPixel(scene, config, trail.back()), 9,
             success ? cv::Scalar(40, 180, 40) : cv::Scalar(30, 30, 230), -1, cv::LINE_AA);
}

}  // namespace sonar::sim
