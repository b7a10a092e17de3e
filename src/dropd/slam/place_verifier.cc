#include "dropd/slam/place_verifier.h"

#include <cmath>

#include <opencv2/calib3d.hpp>
#include <opencv2/core/eigen.hpp>

#include "dropd/core/errors.h"
#include "dropd/slam/keyframe.h"
#include "dropd/slam/map_point.h"

namespace dropd::slam {

void PlaceVerifierOptions::Check() const {
  if (min_matches < 4) throw ConfigError("slam.loop.verify.min_matches", "must be >= 4");
  if (ransac_iterations < 1) throw ConfigError("slam.loop.verify.ransac_iterations", "must be >= 1");
  if (!(ransac_reprojection_px > 0.0)) throw ConfigError("slam.loop.verify.ransac_reprojection_px", "must be positive");
  if (min_ransac_inliers < 4) throw ConfigError("slam.loop.verify.min_ransac_inliers", "must be >= 4");
  if (min_final_inliers < min_optimised_inliers) throw ConfigError("slam.loop.verify.min_final_inliers", "must be >= min_optimised_inliers");
}

PlaceVerifier::PlaceVerifier(const PlaceVerifierOptions& options, const PinholeCamera& camera,
                             const ImageBounds& bounds, const ScalePyramid& pyramid,
                             const MatcherOptions& matcher_options,
                             const PoseOptimizerOptions& pose_options,
                             const DepthNoiseModel& depth_noise, bool depth_is_sensor)
    : options_(options),
      camera_(camera),
      pyramid_(pyramid),
      matcher_options_(matcher_options),
      projection_matcher_(matcher_options, camera, bounds, pyramid),
      descriptor_matcher_(matcher_options, pyramid),
      pose_optimizer_(pose_options, camera),
      depth_noise_(depth_noise),
      depth_is_sensor_(depth_is_sensor) {}

std::optional<Rigid3d> PlaceVerifier::SolvePnpRansac(const Frame& query,
                                                     std::vector<int>* inlier_indices) const {
  std::vector<cv::Point3d> object;
  std::vector<cv::Point2d> image;
  std::vector<int> index;
  for (std::size_t i = 0; i < query.size(); ++i) {
    const MapPoint* mp = query.map_points[i];
    if (mp == nullptr) continue;
    object.emplace_back(mp->position().x(), mp->position().y(), mp->position().z());
    image.emplace_back(query.features->keypoints[i].x(), query.features->keypoints[i].y());
    index.push_back(static_cast<int>(i));
  }
  if (static_cast<int>(object.size()) < options_.min_matches) return std::nullopt;
  cv::Mat rvec, tvec;
  std::vector<int> inliers;
  const bool ok = cv::solvePnPRansac(object, image, cv::Mat(camera_.K()), cv::noArray(), rvec, tvec,
                                     false, options_.ransac_iterations,
                                     static_cast<float>(options_.ransac_reprojection_px), 0.99,
                                     inliers, cv::SOLVEPNP_AP3P);
  if (!ok || static_cast<int>(inliers.size()) < options_.min_ransac_inliers) return std::nullopt;
  cv::Mat R_cv;
  cv::Rodrigues(rvec, R_cv);
  Mat3d R;
  Vec3d t;
  cv::cv2eigen(R_cv, R);
  cv::cv2eigen(tvec, t);
  inlier_indices->clear();
  for (int k : inliers) inlier_indices->push_back(index[k]);
  return Rigid3d(R, t);
}

int PlaceVerifier::Optimise(Frame& query) const {
  std::vector<PoseObservation> observations;
  std::vector<int> indices;
  for (std::size_t i = 0; i < query.size(); ++i) {
    MapPoint* mp = query.map_points[i];
    if (mp == nullptr) continue;
    PoseObservation obs;
    obs.point_world = mp->position();
    obs.pixel = query.features->keypoints[i];
    obs.inv_sigma2_px = pyramid_.inv_sigma2[query.features->levels[i]];
    if (depth_noise_.HasPrior(query.depths[i])) {
      obs.depth = query.depths[i];
      const double pixel_sigma = std::sqrt(pyramid_.sigma2[query.features->levels[i]]);
      obs.inv_sigma_depth = depth_noise_.InvSigma(obs.depth, depth_is_sensor_, pixel_sigma);
    }
    observations.push_back(obs);
    indices.push_back(static_cast<int>(i));
  }
  if (observations.size() < 4) return 0;
  const auto result = pose_optimizer_.Optimize(query.T_cam_world, observations);
  if (!result.T_cam_world.IsFinite()) return 0;
  query.T_cam_world = result.T_cam_world;
  for (std::size_t k = 0; k < indices.size(); ++k) {
    if (result.outliers[k]) query.map_points[indices[k]] = nullptr;
  }
  return result.num_inliers;
}

std::optional<PlaceMatch> PlaceVerifier::Verify(Frame& query, KeyFrame* candidate,
                                                const std::vector<MapPoint*>& neighbourhood) const {
  query.ClearMatches();
  if (candidate == nullptr || candidate->IsBad()) return std::nullopt;
  if (descriptor_matcher_.MatchKeyFrameToFrame(*candidate, query) < options_.min_matches) {
    return std::nullopt;
  }
  std::vector<int> ransac_inliers;
  const auto pose = SolvePnpRansac(query, &ransac_inliers);
  if (!pose) return std::nullopt;
  // Keep only RANSAC inliers, then refine.
  std::vector<MapPoint*> kept(query.size(), nullptr);
  for (int i : ransac_inliers) kept[i] = query.map_points[i];
  query.map_points = kept;
  query.T_cam_world = *pose;
  query.has_pose = true;
  if (Optimise(query) < options_.min_optimised_inliers) return std::nullopt;
  projection_matcher_.MatchPointsWithPose(query, neighbourhood, options_.guided_radius_factor,
                                          options_.guided_max_distance);
  const int inliers = Optimise(query);
  if (inliers < options_.min_final_inliers) return std::nullopt;
  return PlaceMatch{query.T_cam_world, query.map_points, inliers};
}

}  // namespace dropd::slam
