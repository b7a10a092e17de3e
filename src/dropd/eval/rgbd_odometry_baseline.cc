#include "dropd/eval/rgbd_odometry_baseline.h"

#include <opencv2/imgproc.hpp>
#include <opencv2/rgbd.hpp>

#include "dropd/core/errors.h"

namespace dropd::eval {
namespace {

cv::Ptr<cv::rgbd::Odometry> MakeOdometry(const std::string& method, const cv::Mat& K) {
  if (method == "rgbd") return cv::rgbd::RgbdOdometry::create(K);
  if (method == "icp") return cv::rgbd::ICPOdometry::create(K);
  return cv::rgbd::RgbdICPOdometry::create(K);
}

Rigid3d FromRt(const cv::Mat& Rt) {
  Mat3d R;
  Vec3d t;
  for (int r = 0; r < 3; ++r) {
    for (int c = 0; c < 3; ++c) R(r, c) = Rt.at<double>(r, c);
    t(r) = Rt.at<double>(r, 3);
  }
  return Rigid3d(Quatd(R).normalized(), t);
}

}  // namespace

void RgbdOdometryBaselineOptions::Check() const {
  if (method != "rgbd" && method != "icp" && method != "rgbd_icp") {
    throw ConfigError("--method", "expected rgbd, icp or rgbd_icp, got '" + method + "'");
  }
}

RgbdOdometryBaselineResult RunRgbdOdometryBaseline(io::SequenceReader& reader,
                                                   const PinholeCamera& camera,
                                                   perception::DepthEstimator* depth,
                                                   const RgbdOdometryBaselineOptions& options) {
  options.Check();
  const cv::Mat K =
      (cv::Mat_<double>(3, 3) << camera.fx(), 0, camera.cx(), 0, camera.fy(), camera.cy(), 0, 0, 1);
  const auto odometry = MakeOdometry(options.method, K);
  RgbdOdometryBaselineResult result;
  cv::Ptr<cv::rgbd::OdometryFrame> previous;
  Rigid3d T_world_cam;
  while (auto frame = reader.Next()) {
    if (!frame->ok()) continue;
    cv::Mat d = depth != nullptr ? depth->Estimate(*frame) : frame->depth.clone();
    if (d.empty()) continue;
    if (options.ideal_masks && !frame->instance_mask.empty())
      d.setTo(0.0f, frame->instance_mask > 0);
    cv::Mat gray;
    cv::cvtColor(frame->image, gray, cv::COLOR_BGR2GRAY);
    auto current = cv::rgbd::OdometryFrame::create(gray, d);
    if (previous) {
      cv::Mat Rt;
      // compute(src, dst) returns the motion src -> dst: p_prev = Rt p_cur, i.e. T_prev_cur.
      if (odometry->compute(current, previous, Rt)) {
        T_world_cam = T_world_cam * FromRt(Rt);
      } else {
        ++result.failures;
      }
    }
    result.trajectory.push_back({frame->timestamp, T_world_cam});
    previous = current;
  }
  return result;
}

}  // namespace dropd::eval
