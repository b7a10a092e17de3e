#pragma once

// Pinhole camera with the radial-tangential ("plumb bob", OpenCV/TUM) distortion model
// (k1, k2, p1, p2, k3). Pixel coordinates are continuous with (0,0) at the centre of the top-left
// pixel, as in OpenCV. Two pixel grids exist: the raw (distorted) image grid that images and depth
// maps live in, and the ideal undistorted grid with the same K that the SLAM back end works in.

#include <opencv2/core.hpp>
#include <optional>
#include <string>

#include "dropd/core/types.h"

namespace dropd {

struct Distortion {
  double k1 = 0.0;
  double k2 = 0.0;
  double p1 = 0.0;
  double p2 = 0.0;
  double k3 = 0.0;

  bool IsZero() const { return k1 == 0.0 && k2 == 0.0 && p1 == 0.0 && p2 == 0.0 && k3 == 0.0; }
};

class PinholeCamera {
 public:
  PinholeCamera() = default;
  PinholeCamera(int width, int height, double fx, double fy, double cx, double cy,
                const Distortion& distortion = {});

  // Plausibility bounds of Check(). The five plumb-bob coefficients of real lenses, wide angle
  // included, are of order 1 (TUM fr1: k2 = -0.95, k3 = 1.16); a value above this is a typo or
  // another model's parameters, and makes undistortion diverge.
  static constexpr double kMaxDistortionCoefficient = 10.0;
  // How far outside the image the principal point may lie, as a fraction of width/height.
  static constexpr double kPrincipalPointMargin = 0.25;

  // Throws ConfigError (key "camera.<field>") if a value is not usable: size not positive, focal
  // lengths not positive and finite, principal point outside the image by more than the margin,
  // a distortion coefficient not finite or beyond kMaxDistortionCoefficient.
  void Check() const;

  int width() const { return width_; }
  int height() const { return height_; }
  double fx() const { return fx_; }
  double fy() const { return fy_; }
  double cx() const { return cx_; }
  double cy() const { return cy_; }
  const Distortion& distortion() const { return distortion_; }
  bool HasDistortion() const { return !distortion_.IsZero(); }

  // Ideal pinhole projection into the undistorted grid. Requires p_cam.z() > 0.
  Vec2d ProjectUndistorted(const Vec3d& p_cam) const;
  // Projection into the raw (distorted) image grid; nullopt for points at or behind the camera.
  std::optional<Vec2d> Project(const Vec3d& p_cam) const;
  // Jacobian of ProjectUndistorted with respect to the camera-frame point.
  Mat23d ProjectionJacobian(const Vec3d& p_cam) const;

  // 3D point at metric depth z along the ray of an undistorted / raw pixel.
  Vec3d BackprojectUndistorted(const Vec2d& undistorted_pixel, double depth) const;
  Vec3d Backproject(const Vec2d& raw_pixel, double depth) const;

  // Maps between the raw and the undistorted pixel grids. UndistortPixel inverts the distortion by
  // Gauss-Newton; it is exact to ~1e-10 px for the distortion magnitudes of real lenses.
  Vec2d UndistortPixel(const Vec2d& raw_pixel) const;
  Vec2d DistortPixel(const Vec2d& undistorted_pixel) const;

  bool InImage(const Vec2d& pixel, double border = 0.0) const;

  // The same camera for an image resized by `factor` (e.g. 0.5 for half resolution).
  PinholeCamera Scaled(double factor) const;

  cv::Matx33d K() const;
  // OpenCV order (k1, k2, p1, p2, k3).
  cv::Mat DistortionCoefficients() const;
  std::string ToString() const;

 private:
  Vec2d DistortNormalized(const Vec2d& xy) const;
  Eigen::Matrix2d DistortNormalizedJacobian(const Vec2d& xy) const;

  int width_ = 0;
  int height_ = 0;
  double fx_ = 0.0;
  double fy_ = 0.0;
  double cx_ = 0.0;
  double cy_ = 0.0;
  Distortion distortion_;
};

}  // namespace dropd
