#include "dropd/slam/opencv_pose.h"

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

namespace dropd::slam {

namespace {

std::optional<Rigid3d> FromRodrigues(const cv::Mat& rvec, const cv::Mat& tvec) {
  cv::Mat R;
  cv::Rodrigues(rvec, R);
  Mat3d Re;
  Vec3d te;
  cv::cv2eigen(R, Re);
  cv::cv2eigen(tvec, te);
  if (!Re.allFinite() || !te.allFinite()) return std::nullopt;
  return Rigid3d(Re, te);
}

}  // namespace

std::vector<Rigid3d> SolveP3P(const PinholeCamera& camera, const std::array<Vec3d, 3>& X,
                              const std::array<Vec2d, 3>& u) {
  cv::Mat object(3, 3, CV_64F), image(3, 2, CV_64F);
  for (int k = 0; k < 3; ++k) {
    for (int d = 0; d < 3; ++d) object.at<double>(k, d) = X[k][d];
    image.at<double>(k, 0) = u[k].x();
    image.at<double>(k, 1) = u[k].y();
  }
  std::vector<cv::Mat> rvecs, tvecs;
  std::vector<Rigid3d> poses;
  if (cv::solveP3P(object, image, cv::Mat(camera.K()), cv::noArray(), rvecs, tvecs,
                   cv::SOLVEPNP_AP3P) <= 0) {
    return poses;
  }
  for (std::size_t s = 0; s < rvecs.size(); ++s) {
    if (const std::optional<Rigid3d> T = FromRodrigues(rvecs[s], tvecs[s])) poses.push_back(*T);
  }
  return poses;
}

std::optional<Rigid3d> RefinePnP(const PinholeCamera& camera,
                                 const std::vector<cv::Point3d>& object,
                                 const std::vector<cv::Point2d>& image, const Rigid3d& guess) {
  cv::Mat rvec, tvec, R;
  cv::eigen2cv(Mat3d(guess.rotation().toRotationMatrix()), R);
  cv::Rodrigues(R, rvec);
  cv::eigen2cv(Vec3d(guess.translation()), tvec);
  if (!cv::solvePnP(object, image, cv::Mat(camera.K()), cv::noArray(), rvec, tvec,
                    /*useExtrinsicGuess=*/true, cv::SOLVEPNP_ITERATIVE)) {
    return std::nullopt;
  }
  return FromRodrigues(rvec, tvec);
}

}  // namespace dropd::slam
