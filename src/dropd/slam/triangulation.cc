#include "dropd/slam/triangulation.h"

#include <Eigen/SVD>

namespace dropd::slam {

std::optional<Vec3d> TriangulateTwoView(const PinholeCamera& camera, const Rigid3d& T_cam1_world,
                                        const Vec2d& pixel1, const Rigid3d& T_cam2_world,
                                        const Vec2d& pixel2) {
  const auto normalized = [&](const Vec2d& px) {
    return Vec2d((px.x() - camera.cx()) / camera.fx(), (px.y() - camera.cy()) / camera.fy());
  };
  const Eigen::Matrix<double, 3, 4> P1 = T_cam1_world.Matrix3x4();
  const Eigen::Matrix<double, 3, 4> P2 = T_cam2_world.Matrix3x4();
  const Vec2d x1 = normalized(pixel1);
  const Vec2d x2 = normalized(pixel2);
  Eigen::Matrix4d A;
  A.row(0) = x1.x() * P1.row(2) - P1.row(0);
  A.row(1) = x1.y() * P1.row(2) - P1.row(1);
  A.row(2) = x2.x() * P2.row(2) - P2.row(0);
  A.row(3) = x2.y() * P2.row(2) - P2.row(1);
  const Eigen::JacobiSVD<Eigen::Matrix4d> svd(A, Eigen::ComputeFullV);
  const Vec4d h = svd.matrixV().col(3);
  if (std::abs(h(3)) < 1e-12) return std::nullopt;
  const Vec3d point = h.head<3>() / h(3);
  if (!point.allFinite()) return std::nullopt;
  return point;
}

}  // namespace dropd::slam
