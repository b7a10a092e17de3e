#include "dropd/core/pinhole_camera.h"

#include <cmath>
#include <sstream>

#include "dropd/core/assert.h"
#include "dropd/core/errors.h"

namespace dropd {
namespace {
// Gauss-Newton undistortion: iteration cap and convergence threshold in normalised coordinates.
constexpr int kMaxUndistortIterations = 30;
constexpr double kUndistortTolerance = 1e-15;

std::string FormatValue(double value) {
  std::ostringstream text;
  text << value;
  return text.str();
}

// The principal point of a real camera lies near the image centre; one far outside the image is a
// typo or a unit mix-up (e.g. cx for another resolution). Off-centre crops stay within the margin.
void CheckPrincipalPoint(const char* key, double c, int size) {
  if (!std::isfinite(c)) throw ConfigError(key, "must be finite");
  const double margin = PinholeCamera::kPrincipalPointMargin * size;
  if (c < -margin || c > size + margin) {
    throw ConfigError(key, FormatValue(c) + " is outside the image (size " + std::to_string(size) +
                               " px, allowed " + FormatValue(-margin) + " to " +
                               FormatValue(size + margin) + ")");
  }
}
}  // namespace

PinholeCamera::PinholeCamera(int width, int height, double fx, double fy, double cx, double cy,
                             const Distortion& distortion)
    : width_(width), height_(height), fx_(fx), fy_(fy), cx_(cx), cy_(cy), distortion_(distortion) {}

void PinholeCamera::Check() const {
  if (width_ <= 0) throw ConfigError("camera.width", "must be positive");
  if (height_ <= 0) throw ConfigError("camera.height", "must be positive");
  if (!(fx_ > 0.0) || !std::isfinite(fx_)) throw ConfigError("camera.fx", "must be positive");
  if (!(fy_ > 0.0) || !std::isfinite(fy_)) throw ConfigError("camera.fy", "must be positive");
  CheckPrincipalPoint("camera.cx", cx_, width_);
  CheckPrincipalPoint("camera.cy", cy_, height_);
  const double coeffs[] = {distortion_.k1, distortion_.k2, distortion_.p1, distortion_.p2,
                           distortion_.k3};
  const char* names[] = {"camera.k1", "camera.k2", "camera.p1", "camera.p2", "camera.k3"};
  for (int i = 0; i < 5; ++i) {
    if (!std::isfinite(coeffs[i])) throw ConfigError(names[i], "must be finite");
    if (std::abs(coeffs[i]) > kMaxDistortionCoefficient) {
      throw ConfigError(names[i], FormatValue(coeffs[i]) +
                                      " is implausible for a lens (allowed: absolute value at "
                                      "most " +
                                      FormatValue(kMaxDistortionCoefficient) + ")");
    }
  }
}

Vec2d PinholeCamera::ProjectUndistorted(const Vec3d& p_cam) const {
  const double inv_z = 1.0 / p_cam.z();
  return {fx_ * p_cam.x() * inv_z + cx_, fy_ * p_cam.y() * inv_z + cy_};
}

std::optional<Vec2d> PinholeCamera::Project(const Vec3d& p_cam) const {
  if (!(p_cam.z() > 0.0)) return std::nullopt;
  const Vec2d xy(p_cam.x() / p_cam.z(), p_cam.y() / p_cam.z());
  const Vec2d d = DistortNormalized(xy);
  return Vec2d(fx_ * d.x() + cx_, fy_ * d.y() + cy_);
}

Mat23d PinholeCamera::ProjectionJacobian(const Vec3d& p_cam) const {
  const double inv_z = 1.0 / p_cam.z();
  const double inv_z2 = inv_z * inv_z;
  Mat23d j;
  j << fx_ * inv_z, 0.0, -fx_ * p_cam.x() * inv_z2, 0.0, fy_ * inv_z, -fy_ * p_cam.y() * inv_z2;
  return j;
}

Vec3d PinholeCamera::BackprojectUndistorted(const Vec2d& undistorted_pixel, double depth) const {
  return {(undistorted_pixel.x() - cx_) / fx_ * depth, (undistorted_pixel.y() - cy_) / fy_ * depth,
          depth};
}

Vec3d PinholeCamera::Backproject(const Vec2d& raw_pixel, double depth) const {
  return BackprojectUndistorted(UndistortPixel(raw_pixel), depth);
}

Vec2d PinholeCamera::DistortNormalized(const Vec2d& xy) const {
  const double x = xy.x();
  const double y = xy.y();
  const double r2 = x * x + y * y;
  const auto& d = distortion_;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  return {x * radial + 2.0 * d.p1 * x * y + d.p2 * (r2 + 2.0 * x * x),
          y * radial + d.p1 * (r2 + 2.0 * y * y) + 2.0 * d.p2 * x * y};
}

Eigen::Matrix2d PinholeCamera::DistortNormalizedJacobian(const Vec2d& xy) const {
  const double x = xy.x();
  const double y = xy.y();
  const double r2 = x * x + y * y;
  const auto& d = distortion_;
  const double radial = 1.0 + r2 * (d.k1 + r2 * (d.k2 + r2 * d.k3));
  // d(radial)/d(r2), and d(r2)/dx = 2x, d(r2)/dy = 2y.
  const double dradial = d.k1 + r2 * (2.0 * d.k2 + 3.0 * r2 * d.k3);
  Eigen::Matrix2d j;
  j(0, 0) = radial + 2.0 * x * x * dradial + 2.0 * d.p1 * y + 6.0 * d.p2 * x;
  j(0, 1) = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  j(1, 0) = 2.0 * x * y * dradial + 2.0 * d.p1 * x + 2.0 * d.p2 * y;
  j(1, 1) = radial + 2.0 * y * y * dradial + 6.0 * d.p1 * y + 2.0 * d.p2 * x;
  return j;
}

Vec2d PinholeCamera::UndistortPixel(const Vec2d& raw_pixel) const {
  if (!HasDistortion()) return raw_pixel;
  const Vec2d target((raw_pixel.x() - cx_) / fx_, (raw_pixel.y() - cy_) / fy_);
  Vec2d xy = target;
  for (int i = 0; i < kMaxUndistortIterations; ++i) {
    const Vec2d residual = DistortNormalized(xy) - target;
    if (residual.squaredNorm() < kUndistortTolerance * kUndistortTolerance) break;
    xy -= DistortNormalizedJacobian(xy).lu().solve(residual);
  }
  return {fx_ * xy.x() + cx_, fy_ * xy.y() + cy_};
}

Vec2d PinholeCamera::DistortPixel(const Vec2d& undistorted_pixel) const {
  const Vec2d xy((undistorted_pixel.x() - cx_) / fx_, (undistorted_pixel.y() - cy_) / fy_);
  const Vec2d d = DistortNormalized(xy);
  return {fx_ * d.x() + cx_, fy_ * d.y() + cy_};
}

bool PinholeCamera::InImage(const Vec2d& pixel, double border) const {
  return pixel.x() >= border - 0.5 && pixel.y() >= border - 0.5 &&
         pixel.x() < width_ - 0.5 - border && pixel.y() < height_ - 0.5 - border;
}

PinholeCamera PinholeCamera::Scaled(double factor) const {
  DROPD_ASSERT(factor > 0.0, "scale factor must be positive");
  // Pixel centres move with the half-pixel convention: u' = (u + 0.5) * f - 0.5.
  return PinholeCamera(static_cast<int>(std::lround(width_ * factor)),
                       static_cast<int>(std::lround(height_ * factor)), fx_ * factor, fy_ * factor,
                       (cx_ + 0.5) * factor - 0.5, (cy_ + 0.5) * factor - 0.5, distortion_);
}

cv::Matx33d PinholeCamera::K() const { return {fx_, 0.0, cx_, 0.0, fy_, cy_, 0.0, 0.0, 1.0}; }

cv::Mat PinholeCamera::DistortionCoefficients() const {
  const auto& d = distortion_;
  return (cv::Mat_<double>(1, 5) << d.k1, d.k2, d.p1, d.p2, d.k3);
}

std::string PinholeCamera::ToString() const {
  std::ostringstream s;
  s << width_ << "x" << height_ << " fx=" << fx_ << " fy=" << fy_ << " cx=" << cx_ << " cy=" << cy_
    << " k1=" << distortion_.k1 << " k2=" << distortion_.k2 << " p1=" << distortion_.p1
    << " p2=" << distortion_.p2 << " k3=" << distortion_.k3;
  return s.str();
}

}  // namespace dropd
