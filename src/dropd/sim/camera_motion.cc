#include "dropd/sim/camera_motion.h"

#include <limits>

#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {
constexpr double kMinViewDistance = 1e-9;
}  // namespace

double CameraMotion::Duration() const { return std::numeric_limits<double>::infinity(); }

Rigid3d LookAt(const Vec3d& eye, const Vec3d& target, const Vec3d& up, double roll) {
  const Vec3d forward_raw = target - eye;
  if (forward_raw.norm() < kMinViewDistance) {
    throw ConfigError("sim.camera.target", "must differ from the camera position");
  }
  const Vec3d forward = forward_raw.normalized();
  const Vec3d right_raw = forward.cross(up);
  if (right_raw.norm() < kMinViewDistance) {
    throw ConfigError("sim.camera.target", "view direction must not be parallel to 'up'");
  }
  const Vec3d right = right_raw.normalized();
  const Vec3d down = forward.cross(right);
  Mat3d r;
  r.col(0) = right;
  r.col(1) = down;
  r.col(2) = forward;
  const Mat3d rolled = r * Eigen::AngleAxisd(roll, Vec3d::UnitZ()).toRotationMatrix();
  return Rigid3d(rolled, eye);
}

}  // namespace dropd::sim
