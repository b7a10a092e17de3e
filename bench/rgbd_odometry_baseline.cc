// Baseline for docs/results.md (issue "structured depth"): OpenCV contrib's frame-to-frame
// RGB-D odometry (cv::rgbd, Steinbruecker et al. 2011 photometric + ICP) on a TUM-layout sequence,
// fed the same depth DropD gets (the sequence's sensor/exact depth, or a network's prediction),
// poses chained into a TUM trajectory for `dropd eval`. Instance masks of the sequence (synthetic
// sequences have them) can blank dynamic pixels out of the depth ("ideal masks").
//
//   rgbd_odometry_baseline --dataset SEQ --depth sensor|fastdepth|MODEL --out traj.txt
//                          [--method rgbd|icp|rgbd_icp] [--ideal-masks]

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>
#include <spdlog/spdlog.h>

#include <cstdio>

#include "dropd/io/trajectory.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/perception/perception_factory.h"

namespace {

cv::Ptr<cv::rgbd::Odometry> MakeOdometry(const std::string& method, const cv::Mat& K) {
  if (method == "rgbd") return cv::rgbd::RgbdOdometry::create(K);
  if (method == "icp") return cv::rgbd::ICPOdometry::create(K);
  if (method == "rgbd_icp") return cv::rgbd::RgbdICPOdometry::create(K);
  throw std::invalid_argument("--method must be rgbd, icp or rgbd_icp");
}

cv::Mat Gray(const cv::Mat& bgr) {
  cv::Mat gray;
  cv::cvtColor(bgr, gray, cv::COLOR_BGR2GRAY);
  return gray;
}

dropd::Rigid3d FromMat(const cv::Mat& Rt) {
  dropd::Mat3d R;
  dropd::Vec3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = Rt.at<double>(r, c);
    t(r) = Rt.at<double>(r, 3);
  }
  return dropd::Rigid3d(dropd::Quatd(R).normalized(), t);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"OpenCV contrib RGB-D odometry baseline on a TUM-layout sequence"};
  std::string dataset, depth = "sensor", out, method = "rgbd";
  bool ideal_masks = false;
  app.add_option("--dataset", dataset, "TUM-layout sequence folder")->required();
  app.add_option("--depth", depth, "sensor | fastdepth | depth model file");
  app.add_option("--out", out, "TUM trajectory to write")->required();
  app.add_option("--method", method, "rgbd | icp | rgbd_icp");
  app.add_flag("--ideal-masks", ideal_masks, "blank the sequence's instance masks out of the depth");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    dropd::io::TumRgbdReader reader(dataset);
    const dropd::PinholeCamera camera = *reader.Camera();
    const cv::Mat K = (cv::Mat_<double>(3, 3) << camera.fx(), 0, camera.cx(), 0, camera.fy(),
                       camera.cy(), 0, 0, 1);
    const auto odometry = MakeOdometry(method, K);
    std::unique_ptr<dropd::perception::DepthEstimator> estimator;
    if (depth != "sensor") {
      dropd::perception::DepthEstimatorOptions options;
      options.model = depth;
      estimator = dropd::perception::MakeDepthEstimator(options);
    }
    dropd::io::Trajectory trajectory;
    cv::Ptr<cv::rgbd::OdometryFrame> previous;
    dropd::Rigid3d T_world_cam;
    int failures = 0;
    while (auto frame = reader.Next()) {
      if (!frame->ok()) continue;
      cv::Mat d = estimator ? estimator->Estimate(*frame) : frame->depth.clone();
      if (d.empty()) continue;
      if (ideal_masks && !frame->instance_mask.empty()) d.setTo(0.0f, frame->instance_mask > 0);
      auto current = cv::rgbd::OdometryFrame::create(Gray(frame->image), d);
      if (previous) {
        cv::Mat Rt;
        if (odometry->compute(current, previous, Rt)) {
          T_world_cam = T_world_cam * FromMat(Rt);  // Rt = T_prev_cur: p_prev = Rt p_cur
        } else {
          ++failures;  // keep the last pose: a constant-position fallback
        }
      }
      trajectory.push_back({frame->timestamp, T_world_cam});
      previous = current;
    }
    dropd::io::WriteTumTrajectory(out, trajectory);
    std::printf("%zu poses, %d odometry failures -> %s\n", trajectory.size(), failures, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd_odometry_baseline: %s\n", e.what());
    return 2;
  }
}
