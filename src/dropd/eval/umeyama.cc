#include "dropd/eval/umeyama.h"

#include <Eigen/SVD>
#include <cmath>
#include <string>

#include "dropd/core/errors.h"

namespace dropd::eval {
namespace {

constexpr std::size_t kMinPoints = 3;

Vec3d Mean(const std::vector<Vec3d>& points) {
  Vec3d sum = Vec3d::Zero();
  for (const Vec3d& p : points) sum += p;
  return sum / static_cast<double>(points.size());
}

void CheckInput(const std::vector<Vec3d>& source, const std::vector<Vec3d>& target) {
  if (source.size() != target.size()) {
    throw InputError("", "alignment needs corresponding points, got " +
                             std::to_string(source.size()) + " and " +
                             std::to_string(target.size()));
  }
  if (source.size() < kMinPoints) {
    throw InputError("", "alignment needs at least 3 corresponding positions, got " +
                             std::to_string(source.size()));
  }
  for (std::size_t i = 0; i < source.size(); ++i) {
    if (!source[i].allFinite() || !target[i].allFinite()) {
      throw InputError("", "position " + std::to_string(i) + " is not finite");
    }
  }
}

}  // namespace

void UmeyamaOptions::Check() const {
  if (!(degenerate_ratio >= 0.0 && degenerate_ratio < 1.0)) {
    throw ConfigError("umeyama.degenerate_ratio", "must be in [0, 1)");
  }
}

Sim3d Umeyama(const std::vector<Vec3d>& source, const std::vector<Vec3d>& target,
              const UmeyamaOptions& options) {
  options.Check();
  CheckInput(source, target);
  const double n = static_cast<double>(source.size());
  const Vec3d mean_source = Mean(source);
  const Vec3d mean_target = Mean(target);
  Mat3d covariance = Mat3d::Zero();  // (1/n) sum (y - mean_y)(x - mean_x)^T, Umeyama eq. 38
  double source_variance = 0.0;      // (1/n) sum |x - mean_x|^2, eq. 36
  for (std::size_t i = 0; i < source.size(); ++i) {
    const Vec3d x = source[i] - mean_source;
    covariance += (target[i] - mean_target) * x.transpose();
    source_variance += x.squaredNorm();
  }
  covariance /= n;
  source_variance /= n;

  const Eigen::JacobiSVD<Mat3d> svd(covariance, Eigen::ComputeFullU | Eigen::ComputeFullV);
  const Vec3d d = svd.singularValues();
  if (!(d(0) > 0.0) || d(1) <= options.degenerate_ratio * d(0) || !(source_variance > 0.0)) {
    throw InputError("",
                     "alignment is degenerate: the positions coincide or lie on one line, so "
                     "the rotation is not determined");
  }
  Vec3d s = Vec3d::Ones();
  if (svd.matrixU().determinant() * svd.matrixV().determinant() < 0.0) s(2) = -1.0;  // eq. 43
  const Mat3d rotation = svd.matrixU() * s.asDiagonal() * svd.matrixV().transpose();
  const double scale = options.with_scale ? d.dot(s) / source_variance : 1.0;  // eq. 42
  if (!(scale > 0.0) || !std::isfinite(scale)) {
    throw InputError("", "alignment is degenerate: the estimated scale is not positive");
  }
  const Vec3d translation = mean_target - scale * (rotation * mean_source);
  return Sim3d(scale, Quatd(rotation), translation);
}

}  // namespace dropd::eval
