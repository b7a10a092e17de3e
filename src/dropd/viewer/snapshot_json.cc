#include "dropd/viewer/snapshot_json.h"

#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <nlohmann/json.hpp>
#include <vector>

#include "dropd/core/base64.h"
#include "dropd/viewer/frame_painter.h"

namespace dropd::viewer {
namespace {

// Millimetres are far below what a page can show and keep the numbers short.
double Round(double metres) { return std::round(metres * 1000.0) / 1000.0; }

void AppendXyz(const Eigen::Vector3d& p, nlohmann::json* flat) {
  for (int k = 0; k < 3; ++k) flat->push_back(Round(p[k]));
}

// Rotation (row-major) then translation: 12 numbers per pose.
void AppendPose(const Rigid3d& T_world_cam, nlohmann::json* flat) {
  const Mat4d m = T_world_cam.Matrix();
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) flat->push_back(std::round(m(r, c) * 1e4) / 1e4);
  }
  AppendXyz(m.block<3, 1>(0, 3), flat);
}

nlohmann::json PointsJson(const Snapshot& s, int max_points, nlohmann::json* colors) {
  nlohmann::json xyz = nlohmann::json::array();
  *colors = nlohmann::json::array();
  const std::size_t n = s.map_points.size();
  const std::size_t stride = (n + max_points - 1) / static_cast<std::size_t>(max_points);
  for (std::size_t i = 0; i < n; i += std::max<std::size_t>(stride, 1)) {
    const ViewerPoint& p = s.map_points[i];
    AppendXyz(p.position.cast<double>(), &xyz);
    for (int c = 2; c >= 0; --c) colors->push_back(p.color[c]);  // BGR -> RGB
  }
  return xyz;
}

std::string FrameDataUrl(const Snapshot& s, int quality) {
  const cv::Mat picture = PaintFrame(s);
  if (picture.empty()) return "";
  std::vector<std::uint8_t> jpeg;
  cv::imencode(".jpg", picture, jpeg, {cv::IMWRITE_JPEG_QUALITY, quality});
  return "data:image/jpeg;base64," + Base64Encode(jpeg);
}

}  // namespace

std::string SnapshotToJson(const Snapshot& s, const SnapshotJsonOptions& options) {
  nlohmann::json j;
  j["frame"] = s.frame_index;
  j["timestamp"] = s.timestamp;
  j["state"] = s.state;
  j["method"] = s.method;
  j["fps"] = std::round(s.tracking_fps * 10.0) / 10.0;
  j["inliers"] = s.inliers;
  j["keypoints"] = s.keypoints.size();
  j["finished"] = s.finished;
  j["map_points"] = s.total_map_points;
  nlohmann::json colors;
  j["points"] = PointsJson(s, options.max_points, &colors);
  j["colors"] = std::move(colors);
  j["keyframes"] = nlohmann::json::array();
  for (const Rigid3d& T : s.keyframes) AppendPose(T, &j["keyframes"]);
  j["trajectory"] = nlohmann::json::array();
  for (const Eigen::Vector3f& c : s.trajectory) AppendXyz(c.cast<double>(), &j["trajectory"]);
  j["pose"] = nlohmann::json::array();
  if (s.T_world_cam) AppendPose(*s.T_world_cam, &j["pose"]);
  j["image"] = FrameDataUrl(s, options.jpeg_quality);
  return j.dump();
}

}  // namespace dropd::viewer
