// The JSON the page receives: known values for state, points (rounded, RGB), poses and the
// trajectory; large maps subsampled to the limit; the frame as a JPEG data: URL that decodes to
// the frame's size with the mask and keypoints drawn; base64 known answers.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdint>
#include <nlohmann/json.hpp>
#include <string>
#include <vector>

#include "dropd/viewer/frame_painter.h"
#include "dropd/viewer/snapshot_json.h"

namespace dropd::viewer {
namespace {

using ::testing::StartsWith;

// Inverse of Base64Encode, enough for the test to look inside the data: URL.
std::vector<std::uint8_t> Base64Decode(const std::string& text) {
  const std::string alphabet = "ABCDEFGHIJKLMNOPQRSTUVWXYZabcdefghijklmnopqrstuvwxyz0123456789+/";
  std::vector<std::uint8_t> out;
  std::uint32_t bits = 0;
  int count = 0;
  for (char c : text) {
    if (c == '=') break;
    bits = (bits << 6) | static_cast<std::uint32_t>(alphabet.find(c));
    count += 6;
    if (count >= 8) {
      count -= 8;
      out.push_back(static_cast<std::uint8_t>((bits >> count) & 0xff));
    }
  }
  return out;
}

Snapshot MakeSnapshot() {
  Snapshot s;
  s.frame_index = 42;
  s.timestamp = 1.5;
  s.state = "ok";
  s.method = "motion_model";
  s.tracking_fps = 23.456;
  s.inliers = 120;
  s.image = cv::Mat(48, 64, CV_8UC3, cv::Scalar(128, 128, 128));
  s.dynamic_mask = cv::Mat::zeros(48, 64, CV_8UC1);
  s.dynamic_mask(cv::Rect(0, 0, 20, 48)).setTo(255);  // left third is "a person"
  s.keypoints = {cv::KeyPoint(40.f, 24.f, 7.f), cv::KeyPoint(55.f, 10.f, 7.f)};
  s.has_depth = {true, false};
  s.map_points = {{Eigen::Vector3f(1.0001f, -2.f, 3.f), cv::Vec3b(10, 20, 30)},
                  {Eigen::Vector3f(0.f, 0.5f, 4.f), cv::Vec3b(200, 100, 0)}};
  s.total_map_points = 2;
  s.keyframes.push_back(Rigid3d());
  s.keyframes.push_back(Rigid3d(Quatd::Identity(), Vec3d(0.1, 0.2, 0.3)));
  s.trajectory = {Eigen::Vector3f(0, 0, 0), Eigen::Vector3f(0.05f, 0, 0),
                  Eigen::Vector3f(0.1f, 0, 0)};
  s.T_world_cam = Rigid3d(Quatd::Identity(), Vec3d(0.1, 0.2, 0.3));
  return s;
}

TEST(SnapshotJsonTest, HoldsStateMapAndPoses) {
  const auto j = nlohmann::json::parse(SnapshotToJson(MakeSnapshot(), {}));
  EXPECT_EQ(j["frame"], 42);
  EXPECT_EQ(j["state"], "ok");
  EXPECT_EQ(j["method"], "motion_model");
  EXPECT_DOUBLE_EQ(j["fps"].get<double>(), 23.5);
  EXPECT_EQ(j["keypoints"], 2);
  EXPECT_EQ(j["map_points"], 2);
  EXPECT_FALSE(j["finished"].get<bool>());
  const std::vector<double> points = j["points"];
  EXPECT_EQ(points, (std::vector<double>{1.0, -2.0, 3.0, 0.0, 0.5, 4.0}));  // millimetres
  const std::vector<int> colors = j["colors"];
  EXPECT_EQ(colors, (std::vector<int>{30, 20, 10, 0, 100, 200}));  // BGR -> RGB
  ASSERT_EQ(j["keyframes"].size(), 24u);                           // 12 per keyframe
  EXPECT_DOUBLE_EQ(j["keyframes"][0].get<double>(), 1.0);          // identity rotation, row-major
  EXPECT_DOUBLE_EQ(j["keyframes"][12 + 9].get<double>(), 0.1);
  EXPECT_DOUBLE_EQ(j["keyframes"][12 + 11].get<double>(), 0.3);
  EXPECT_EQ(j["trajectory"].size(), 9u);
  ASSERT_EQ(j["pose"].size(), 12u);
  EXPECT_DOUBLE_EQ(j["pose"][10].get<double>(), 0.2);
}

TEST(SnapshotJsonTest, UntrackedFrameHasNoPoseAndEmptyImageStaysEmpty) {
  Snapshot s;
  s.state = "lost";
  const auto j = nlohmann::json::parse(SnapshotToJson(s, {}));
  EXPECT_TRUE(j["pose"].empty());
  EXPECT_EQ(j["image"], "");
  EXPECT_TRUE(j["points"].empty());
}

TEST(SnapshotJsonTest, SubsamplesLargeMapsToTheLimit) {
  Snapshot s;
  for (int i = 0; i < 1000; ++i) s.map_points.push_back({Eigen::Vector3f(i, 0, 0), {}});
  s.total_map_points = 1000;
  SnapshotJsonOptions options;
  options.max_points = 100;
  const auto j = nlohmann::json::parse(SnapshotToJson(s, options));
  ASSERT_EQ(j["points"].size(), 300u);
  EXPECT_EQ(j["colors"].size(), 300u);
  EXPECT_EQ(j["map_points"], 1000);                      // the page says how many there are in all
  EXPECT_DOUBLE_EQ(j["points"][3].get<double>(), 10.0);  // every 10th point
}

TEST(SnapshotJsonTest, FrameIsAJpegOfTheFrameWithMaskAndKeypointsDrawn) {
  const auto j = nlohmann::json::parse(SnapshotToJson(MakeSnapshot(), {}));
  const std::string url = j["image"];
  ASSERT_THAT(url, StartsWith("data:image/jpeg;base64,"));
  const cv::Mat jpeg = cv::imdecode(Base64Decode(url.substr(23)), cv::IMREAD_COLOR);
  ASSERT_FALSE(jpeg.empty());
  EXPECT_EQ(jpeg.cols, 64);
  EXPECT_EQ(jpeg.rows, 48);
  // The masked left part is tinted red, the rest stays gray.
  const cv::Scalar masked = cv::mean(jpeg(cv::Rect(2, 2, 14, 44)));
  const cv::Scalar clear = cv::mean(jpeg(cv::Rect(24, 30, 10, 14)));
  EXPECT_GT(masked[2] - masked[0], 60.0);
  EXPECT_LT(std::abs(clear[2] - clear[0]), 15.0);
}

TEST(FramePainterTest, DrawsKeypointsByKind) {
  Snapshot s = MakeSnapshot();
  s.dropped_by_geometry = {false, true};
  const cv::Mat picture = PaintFrame(s);
  ASSERT_EQ(picture.size(), s.image.size());
  const cv::Vec3b on_circle = picture.at<cv::Vec3b>(24, 43);           // radius 3 right of (40, 24)
  EXPECT_GT(on_circle[1], on_circle[2] + 40);                          // green: has depth
  const cv::Vec3b on_cross = picture.at<cv::Vec3b>(10, 55);            // centre of the dropped one
  EXPECT_GT(on_cross[2], on_cross[1] + 80);                            // red
  EXPECT_EQ(s.image.at<cv::Vec3b>(24, 43), cv::Vec3b(128, 128, 128));  // input untouched
}

}  // namespace
}  // namespace dropd::viewer
