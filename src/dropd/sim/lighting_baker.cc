#include "dropd/sim/lighting_baker.h"

#include <opencv2/imgproc.hpp>

namespace dropd::sim {
namespace {
constexpr int kGainGridStep = 8;  // texels between gain samples; the gain varies over decimetres
}  // namespace

cv::Mat BakeLighting(const cv::Mat& albedo, const SurfacePolygon& polygon,
                     const Lighting& lighting) {
  // Affine map texel (u, v) -> world point on the polygon's plane, from its first three vertices.
  const Vec3d e1 = polygon.vertices[1] - polygon.vertices[0];
  const Vec3d e2 = polygon.vertices[2] - polygon.vertices[0];
  Eigen::Matrix2d duv;
  duv << polygon.uv[1].x() - polygon.uv[0].x(), polygon.uv[2].x() - polygon.uv[0].x(),
      polygon.uv[1].y() - polygon.uv[0].y(), polygon.uv[2].y() - polygon.uv[0].y();
  Eigen::Matrix<double, 3, 2> edges;
  edges.col(0) = e1;
  edges.col(1) = e2;
  const Eigen::Matrix<double, 3, 2> jacobian = edges * duv.inverse();
  const std::vector<Vec3d> lights = lighting.WorldPositions();

  const int gw = albedo.cols / kGainGridStep + 2;
  const int gh = albedo.rows / kGainGridStep + 2;
  cv::Mat grid(gh, gw, CV_32FC1);
  for (int j = 0; j < gh; ++j) {
    for (int i = 0; i < gw; ++i) {
      // Grid node (i, j) sits at texel coordinate i * step (corner-aligned resize below).
      const Vec2d uv(static_cast<double>(i * kGainGridStep),
                     static_cast<double>(j * kGainGridStep));
      const Vec3d p = polygon.vertices[0] + jacobian * (uv - polygon.uv[0]);
      grid.at<float>(j, i) = static_cast<float>(lighting.Gain(p, polygon.normal, lights));
    }
  }
  // Upsample node values to texel centres: texel x + 0.5 lies at grid coordinate (x + 0.5) / step.
  const double inv_step = 1.0 / kGainGridStep;
  const cv::Matx23d texel_to_grid(inv_step, 0.0, 0.5 * inv_step, 0.0, inv_step, 0.5 * inv_step);
  cv::Mat gain;
  cv::warpAffine(grid, gain, texel_to_grid, albedo.size(), cv::INTER_LINEAR | cv::WARP_INVERSE_MAP,
                 cv::BORDER_REPLICATE);
  cv::Mat out(albedo.size(), CV_8UC3);
  for (int y = 0; y < albedo.rows; ++y) {
    const auto* in = albedo.ptr<cv::Vec3b>(y);
    const float* g = gain.ptr<float>(y);
    auto* o = out.ptr<cv::Vec3b>(y);
    for (int x = 0; x < albedo.cols; ++x) {
      for (int c = 0; c < 3; ++c) o[x][c] = cv::saturate_cast<uchar>(in[x][c] * g[x]);
    }
  }
  return out;
}

}  // namespace dropd::sim
