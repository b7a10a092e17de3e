#include "dropd/core/so3.h"

#include <cmath>

namespace dropd::so3 {
namespace {
// Below this angle (radians) the closed forms lose precision; use second-order Taylor series.
constexpr double kSmallAngle = 1e-7;
}  // namespace

Mat3d Hat(const Vec3d& v) {
  Mat3d m;
  m << 0.0, -v.z(), v.y(), v.z(), 0.0, -v.x(), -v.y(), v.x(), 0.0;
  return m;
}

Quatd ExpQuat(const Vec3d& rotation_vector) {
  const double theta = rotation_vector.norm();
  const double half = 0.5 * theta;
  double imag_factor;
  double real;
  if (theta < kSmallAngle) {
    const double theta_sq = theta * theta;
    imag_factor = 0.5 - theta_sq / 48.0;
    real = 1.0 - theta_sq / 8.0;
  } else {
    imag_factor = std::sin(half) / theta;
    real = std::cos(half);
  }
  Quatd q(real, imag_factor * rotation_vector.x(), imag_factor * rotation_vector.y(),
          imag_factor * rotation_vector.z());
  q.normalize();
  return q;
}

Mat3d Exp(const Vec3d& rotation_vector) { return ExpQuat(rotation_vector).toRotationMatrix(); }

Vec3d Log(const Quatd& q_in) {
  Quatd q = q_in.normalized();
  // Pick the hemisphere with w >= 0 so the angle lies in [0, pi].
  if (q.w() < 0.0) q.coeffs() = -q.coeffs();
  const Vec3d imag = q.vec();
  const double sin_half = imag.norm();
  if (sin_half < kSmallAngle) {
    // theta ~= 2 * sin_half, and 2 * atan2(s, w) / s ~= 2 / w * (1 - s^2 / (3 w^2)).
    const double w = q.w();
    return (2.0 / w - 2.0 * sin_half * sin_half / (3.0 * w * w * w)) * imag;
  }
  const double theta = 2.0 * std::atan2(sin_half, q.w());
  return (theta / sin_half) * imag;
}

Vec3d Log(const Mat3d& rotation) { return Log(Quatd(rotation)); }

Mat3d LeftJacobian(const Vec3d& phi) {
  const double theta = phi.norm();
  const Mat3d w = Hat(phi);
  if (theta < 1e-5) return Mat3d::Identity() + 0.5 * w + w * w / 6.0;
  const double theta_sq = theta * theta;
  return Mat3d::Identity() + (1.0 - std::cos(theta)) / theta_sq * w +
         (theta - std::sin(theta)) / (theta_sq * theta) * w * w;
}

Mat3d LeftJacobianInverse(const Vec3d& phi) {
  const double theta = phi.norm();
  const Mat3d w = Hat(phi);
  if (theta < 1e-5) return Mat3d::Identity() - 0.5 * w + w * w / 12.0;
  const double half = 0.5 * theta;
  const double cot_half = std::cos(half) / std::sin(half);
  return Mat3d::Identity() - 0.5 * w + (1.0 - half * cot_half) / (theta * theta) * w * w;
}

Mat3d RightJacobian(const Vec3d& phi) { return LeftJacobian(-phi); }

Mat3d RightJacobianInverse(const Vec3d& phi) { return LeftJacobianInverse(-phi); }

}  // namespace dropd::so3
