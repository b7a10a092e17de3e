// Frontend fusion logic with fake modules whose answers are known: mask filtering, depth lookup
// and backprojection, degradation when modules fail, and sequential == threaded output.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <future>
#include <stdexcept>
#include <string>
#include <utility>

#include "common/rect_instance.h"
#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/frontend/frontend.h"
#include "dropd/perception/orb_detector.h"

namespace dropd::frontend {
namespace {

using perception::Instance;

// Depth map from a function of the pixel; can fail on demand.
class FakeDepth : public perception::DepthEstimator {
 public:
  explicit FakeDepth(std::function<float(int, int)> depth, bool fail = false, bool sensor = true,
                     int* calls = nullptr)
      : depth_(std::move(depth)), fail_(fail), sensor_(sensor), calls_(calls) {}
  cv::Mat Estimate(const io::InputFrame& frame) override {
    if (calls_ != nullptr) ++*calls_;
    if (fail_) throw ModelError("fake", "depth network exploded");
    cv::Mat d(frame.image.size(), CV_32FC1);
    for (int v = 0; v < d.rows; ++v) {
      for (int u = 0; u < d.cols; ++u) d.at<float>(v, u) = depth_(u, v);
    }
    return d;
  }
  std::string Name() const override { return "fake_depth"; }
  bool IsSensor() const override { return sensor_; }

 private:
  std::function<float(int, int)> depth_;
  bool fail_;
  bool sensor_;
  int* calls_;
};

// One person whose mask is a rectangle.
class FakeSegmenter : public perception::InstanceSegmenter {
 public:
  FakeSegmenter(cv::Rect person, bool fail, int* calls = nullptr)
      : person_(person), fail_(fail), calls_(calls) {}
  std::vector<Instance> Segment(const io::InputFrame& frame) override {
    if (calls_ != nullptr) ++*calls_;
    if (fail_) throw std::runtime_error("segmenter exploded");
    // The chair is a static class: it must not mask anything.
    return {testing::RectInstance(frame.image.size(), 0, person_),
            testing::RectInstance(frame.image.size(), 56, cv::Rect(0, 0, 100, 100))};
  }
  std::string Name() const override { return "fake_seg"; }

 private:
  cv::Rect person_;
  bool fail_;
  int* calls_;
};

// A regular grid of keypoints at integer pixels, level 0, budget respected.
class GridDetector : public perception::KeypointDetector {
 public:
  std::vector<cv::KeyPoint> Detect(const cv::Mat& gray, int budget) override {
    std::vector<cv::KeyPoint> kps;
    for (int y = 24; y < gray.rows - 24; y += 12) {
      for (int x = 24; x < gray.cols - 24; x += 12) {
        if (static_cast<int>(kps.size()) < budget) kps.emplace_back(x, y, 31.0f, 0.0f, 1.0f, 0);
      }
    }
    return kps;
  }
  std::string Name() const override { return "grid"; }
};

PinholeCamera Fr1Camera() { return CameraPreset("tum_fr1"); }

io::InputFrame TexturedFrame(cv::Size size) {
  io::InputFrame frame;
  frame.index = 7;
  frame.timestamp = 1305031102.175304;
  frame.image = cv::Mat(size, CV_8UC3);
  cv::RNG(11).fill(frame.image, cv::RNG::UNIFORM, 0, 255);
  cv::GaussianBlur(frame.image, frame.image, cv::Size(5, 5), 1.5);
  return frame;
}

struct Setup {
  bool with_segmenter = true;
  bool segmenter_fails = false;
  bool depth_fails = false;
  int threads = 0;
  bool orb = false;
  int segmentation_every = 1;
  int carried_mask_growth_px = 4;
  int* segmenter_calls = nullptr;
  bool hold_masked = false;
  int depth_every = 1;
  bool depth_sensor = true;
  int* depth_calls = nullptr;
  bool async_segmentation = false;
  bool stagger_depth = true;
  std::function<std::unique_ptr<perception::InstanceSegmenter>()> make_segmenter = nullptr;
};

const cv::Rect kPerson(200, 150, 100, 120);

std::unique_ptr<Frontend> MakeFrontend(const Setup& s) {
  Frontend::Options options;
  options.num_threads = s.threads;
  options.feature_budget = 2000;
  options.segmentation_every = s.segmentation_every;
  options.carried_mask_growth_px = s.carried_mask_growth_px;
  options.hold_masked_keypoints = s.hold_masked;
  options.depth_every = s.depth_every;
  options.async_segmentation = s.async_segmentation;
  options.stagger_depth = s.stagger_depth;
  std::unique_ptr<perception::KeypointDetector> detector;
  if (s.orb) {
    detector = std::make_unique<perception::OrbDetector>(perception::OrbDetector::Options{});
  } else {
    detector = std::make_unique<GridDetector>();
  }
  auto depth =
      std::make_unique<FakeDepth>([](int u, int v) { return 1.0f + 0.002f * u + 0.001f * v; },
                                  s.depth_fails, s.depth_sensor, s.depth_calls);
  std::unique_ptr<perception::InstanceSegmenter> seg;
  if (s.make_segmenter) {
    seg = s.make_segmenter();
  } else if (s.with_segmenter) {
    seg = std::make_unique<FakeSegmenter>(kPerson, s.segmenter_fails, s.segmenter_calls);
  }
  perception::DynamicMaskFilterOptions mask;
  mask.dilation_radius_px = 15;
  return std::make_unique<Frontend>(Fr1Camera(), std::move(depth), std::move(detector),
                                    std::move(seg), mask, options);
}

double DistanceToRect(const cv::Point2f& p, const cv::Rect& r) {
  const double dx = std::max({static_cast<double>(r.x) - p.x, 0.0, p.x - (r.x + r.width - 1.0)});
  const double dy = std::max({static_cast<double>(r.y) - p.y, 0.0, p.y - (r.y + r.height - 1.0)});
  return std::hypot(dx, dy);
}

TEST(FrontendTest, KeypointsInsideTheDilatedMaskAreRemoved) {
  auto frontend = MakeFrontend({});
  const io::InputFrame frame = TexturedFrame({640, 480});
  const FeatureFrame out = frontend->Process(frame);
  ASSERT_TRUE(out.ok()) << out.error;
  const std::vector<cv::KeyPoint> all = GridDetector().Detect(cv::Mat(480, 640, CV_8UC1), 2000);
  int expected_removed = 0;
  for (const cv::KeyPoint& kp : all)
    expected_removed += DistanceToRect(kp.pt, kPerson) <= 15.0 ? 1 : 0;
  EXPECT_GT(expected_removed, 100);
  EXPECT_EQ(out.num_detected, static_cast<int>(all.size()));
  EXPECT_EQ(out.num_removed_dynamic, expected_removed);
  EXPECT_EQ(out.size(), all.size() - static_cast<std::size_t>(expected_removed));
  for (const cv::KeyPoint& kp : out.keypoints)
    EXPECT_GT(DistanceToRect(kp.pt, kPerson), 15.0) << kp.pt;
  ASSERT_FALSE(out.dynamic_mask.empty());
  EXPECT_EQ(out.dynamic_mask.at<uchar>(10, 10), 0);  // the chair is static
  EXPECT_EQ(out.dynamic_mask.at<uchar>(kPerson.y - 14, kPerson.x + 10), 255);  // dilated edge
}

TEST(FrontendTest, MaskedKeypointsAreHeldWithTheirInstanceOnlyWhenAsked) {
  // Off (the default): the class masks drop keypoints and nothing is held.
  const io::InputFrame frame = TexturedFrame({640, 480});
  const FeatureFrame dropped = MakeFrontend({})->Process(frame);
  EXPECT_TRUE(dropped.held.empty());
  struct Setup hold;
  hold.hold_masked = true;
  const FeatureFrame out = MakeFrontend(hold)->Process(frame);
  ASSERT_TRUE(out.ok()) << out.error;
  // The frame's own keypoints are what they were without holding; every dropped one is held.
  EXPECT_EQ(out.size(), dropped.size());
  EXPECT_EQ(out.num_removed_dynamic, dropped.num_removed_dynamic);
  ASSERT_EQ(static_cast<int>(out.held.size()), out.num_removed_dynamic);
  EXPECT_EQ(out.held.descriptors.rows, out.num_removed_dynamic);
  EXPECT_EQ(out.held.instance_classes, std::vector<int>{0});  // the person, not the chair
  const PinholeCamera camera = Fr1Camera();
  int on_body = 0;
  for (std::size_t j = 0; j < out.held.size(); ++j) {
    const cv::Point2f p = out.held.keypoints[j].pt;
    EXPECT_EQ(out.held.instance[j], 0);
    // On the instance exactly when inside the undilated rectangle, else on the 15 px margin.
    EXPECT_EQ(out.held.on_instance[j], kPerson.contains(cv::Point(cvRound(p.x), cvRound(p.y))))
        << p;
    on_body += out.held.on_instance[j];
    EXPECT_NEAR(out.held.depths[j], 1.0 + 0.002 * p.x + 0.001 * p.y, 1e-4);
    EXPECT_LT((out.held.undistorted[j] - camera.UndistortPixel(Vec2d(p.x, p.y))).norm(), 1e-9);
  }
  EXPECT_GT(on_body, 50);
  EXPECT_LT(on_body, static_cast<int>(out.held.size()));
}

TEST(FrontendTest, DepthLookupAndBackprojectionGiveKnownPoints) {
  auto frontend = MakeFrontend({.with_segmenter = false});
  const FeatureFrame out = frontend->Process(TexturedFrame({640, 480}));
  ASSERT_TRUE(out.ok());
  ASSERT_GT(out.size(), 1000u);
  EXPECT_EQ(out.num_without_depth, 0);
  EXPECT_TRUE(out.depth_is_sensor);
  EXPECT_EQ(out.depth_source, "fake_depth");
  const PinholeCamera camera = Fr1Camera();
  for (std::size_t i = 0; i < out.size(); ++i) {
    const cv::Point2f& pt = out.keypoints[i].pt;
    const double expected_depth = 1.0f + 0.002f * pt.x + 0.001f * pt.y;  // integer pixels
    ASSERT_NEAR(out.depths[i], expected_depth, 1e-6);
    const Vec3d& p = out.points_cam[i];
    EXPECT_NEAR(p.z(), expected_depth, 1e-9);
    // Independent of the backprojection code: projecting P through the distortion model must
    // land on the raw pixel the keypoint was detected at.
    const auto raw = camera.Project(p);
    ASSERT_TRUE(raw.has_value());
    EXPECT_NEAR(raw->x(), pt.x, 1e-6);
    EXPECT_NEAR(raw->y(), pt.y, 1e-6);
    // And P = d K^-1 [u_undistorted 1].
    EXPECT_NEAR(p.x(), expected_depth * (out.undistorted[i].x() - camera.cx()) / camera.fx(), 1e-9);
    EXPECT_NEAR(p.y(), expected_depth * (out.undistorted[i].y() - camera.cy()) / camera.fy(), 1e-9);
  }
  EXPECT_EQ(out.descriptors.rows, static_cast<int>(out.size()));
  EXPECT_EQ(out.descriptors.cols, 32);
  EXPECT_EQ(out.depth_map.type(), CV_32FC1);
  EXPECT_FALSE(out.gray.empty());
  EXPECT_TRUE(out.color.empty());
  for (const char* key : {"depth", "keypoints", "descriptors", "fusion", "total"}) {
    EXPECT_TRUE(out.timings_ms.count(key)) << key;
  }
  EXPECT_EQ(out.timings_ms.count("segmentation"), 0u);
}

TEST(FrontendTest, SequentialAndThreadedModesGiveIdenticalOutput) {
  const io::InputFrame frame = TexturedFrame({640, 480});
  const FeatureFrame a = MakeFrontend({.threads = 0, .orb = true})->Process(frame);
  const FeatureFrame b = MakeFrontend({.threads = 2, .orb = true})->Process(frame);
  const FeatureFrame c = MakeFrontend({.threads = 3, .orb = true})->Process(frame);
  ASSERT_GT(a.size(), 500u);
  for (const FeatureFrame* other : {&b, &c}) {
    ASSERT_EQ(other->size(), a.size());
    EXPECT_EQ(other->num_removed_dynamic, a.num_removed_dynamic);
    EXPECT_EQ(cv::norm(other->descriptors, a.descriptors, cv::NORM_HAMMING), 0.0);
    for (std::size_t i = 0; i < a.size(); ++i) {
      ASSERT_EQ(other->keypoints[i].pt, a.keypoints[i].pt);
      ASSERT_EQ(other->keypoints[i].angle, a.keypoints[i].angle);
      ASSERT_EQ(other->depths[i], a.depths[i]);
      ASSERT_EQ(other->points_cam[i], a.points_cam[i]);
    }
  }
}

TEST(FrontendTest, DegradesGracefullyWhenModulesFail) {
  const io::InputFrame frame = TexturedFrame({640, 480});
  const std::size_t all = GridDetector().Detect(cv::Mat(480, 640, CV_8UC1), 2000).size();
  const FeatureFrame no_seg = MakeFrontend({.with_segmenter = false})->Process(frame);
  EXPECT_EQ(no_seg.size(), all);
  EXPECT_TRUE(no_seg.dynamic_mask.empty());
  const FeatureFrame failed_seg = MakeFrontend({.segmenter_fails = true})->Process(frame);
  EXPECT_TRUE(failed_seg.ok());
  EXPECT_EQ(failed_seg.size(), all);
  EXPECT_EQ(failed_seg.num_removed_dynamic, 0);
  const FeatureFrame failed_depth =
      MakeFrontend({.depth_fails = true, .threads = 2})->Process(frame);
  EXPECT_TRUE(failed_depth.ok());
  EXPECT_EQ(failed_depth.num_without_depth, static_cast<int>(failed_depth.size()));
  for (const double d : failed_depth.depths) EXPECT_EQ(d, 0.0);
  EXPECT_TRUE(failed_depth.depth_map.empty());
  io::InputFrame broken;
  broken.index = 3;
  broken.error = "cannot decode rgb/3.png";
  const FeatureFrame lost = MakeFrontend({})->Process(broken);
  EXPECT_FALSE(lost.ok());
  EXPECT_EQ(lost.error, "cannot decode rgb/3.png");
  EXPECT_EQ(lost.index, 3u);
  EXPECT_EQ(lost.size(), 0u);
}

TEST(FrontendTest, RejectsMismatchedImagesAndMissingModules) {
  auto frontend = MakeFrontend({});
  // A frame of another size is skipped like an unreadable one, with its file named.
  io::InputFrame small = TexturedFrame({320, 240});
  small.image_path = "rgb/small.png";
  const FeatureFrame skipped = frontend->Process(small);
  EXPECT_FALSE(skipped.ok());
  EXPECT_NE(skipped.error.find("rgb/small.png: image is 320x240 but the camera is 640x480"),
            std::string::npos)
      << skipped.error;
  Frontend::Options options;
  EXPECT_THROW(
      Frontend(Fr1Camera(), nullptr, std::make_unique<GridDetector>(), nullptr, {}, options),
      ConfigError);
  options.feature_budget = 0;
  EXPECT_THROW(options.Check(), ConfigError);
}

// frontend.segmentation_every: the segmenter runs on frames 0, 3, 6, ...; the frames between get
// its mask grown by carried_mask_growth_px per frame since, so they remove more keypoints, and a
// freshly segmented frame removes exactly what the first did.
TEST(FrontendTest, SegmentationEveryNFramesCarriesAGrowingMask) {
  int calls = 0;
  dropd::frontend::Setup setup;
  setup.segmentation_every = 3;
  setup.carried_mask_growth_px = 6;
  setup.segmenter_calls = &calls;
  auto frontend = MakeFrontend(setup);
  const io::InputFrame frame = TexturedFrame({640, 480});
  std::vector<int> removed;
  for (int i = 0; i < 4; ++i) removed.push_back(frontend->Process(frame).num_removed_dynamic);
  EXPECT_EQ(calls, 2);
  EXPECT_GT(removed[1], removed[0]);
  EXPECT_GT(removed[2], removed[1]);
  EXPECT_EQ(removed[3], removed[0]);
  dropd::frontend::Setup bad;
  bad.segmentation_every = 0;
  EXPECT_THROW(MakeFrontend(bad), ConfigError);
}

// With held keypoints, the frames between segmentations hold the keypoints the carried labels
// cover with the same instance, so the static-instance gate sees the person on every frame; the
// carried mask's growth ring is dropped, not held.
TEST(FrontendTest, CarriedFramesHoldKeypointsWithTheLastSegmentedInstance) {
  int calls = 0;
  auto frontend = MakeFrontend({.segmentation_every = 3,
                                .carried_mask_growth_px = 6,
                                .segmenter_calls = &calls,
                                .hold_masked = true});
  const io::InputFrame frame = TexturedFrame({640, 480});
  const FeatureFrame segmented = frontend->Process(frame);
  const FeatureFrame carried = frontend->Process(frame);
  EXPECT_EQ(calls, 1);
  ASSERT_FALSE(segmented.held.empty());
  ASSERT_EQ(carried.held.size(), segmented.held.size());
  EXPECT_EQ(carried.held.instance_classes, segmented.held.instance_classes);
  for (std::size_t j = 0; j < carried.held.size(); ++j) {
    EXPECT_EQ(carried.held.keypoints[j].pt, segmented.held.keypoints[j].pt);
    EXPECT_EQ(carried.held.instance[j], segmented.held.instance[j]);
    EXPECT_EQ(carried.held.on_instance[j], segmented.held.on_instance[j]);
  }
  // The grown mask removes more than it holds: the ring beyond the labels is dropped.
  EXPECT_GT(carried.num_removed_dynamic, static_cast<int>(carried.held.size()));
}

// frontend.depth_every: a depth network runs on frames 0, 3, 6, ...; the frames between keep
// every keypoint, without depth and marked depth_skipped (the back end tracks them and makes no
// keyframe of them). A request from the back end brings depth forward to the next frame and
// restarts the count from there; sensor depth is read on every frame.
TEST(FrontendTest, DepthEveryNFramesSkipsThePredictionBetweenAndHonoursRequests) {
  int calls = 0;
  auto frontend = MakeFrontend(
      {.with_segmenter = false, .depth_every = 3, .depth_sensor = false, .depth_calls = &calls});
  const io::InputFrame frame = TexturedFrame({640, 480});
  std::vector<FeatureFrame> out;
  for (int i = 0; i < 4; ++i) out.push_back(frontend->Process(frame));
  EXPECT_EQ(calls, 2);
  for (int i : {0, 3}) {
    EXPECT_FALSE(out[i].depth_skipped) << i;
    EXPECT_EQ(out[i].num_without_depth, 0) << i;
    EXPECT_FALSE(out[i].depth_map.empty()) << i;
  }
  for (int i : {1, 2}) {
    EXPECT_TRUE(out[i].depth_skipped) << i;
    ASSERT_EQ(out[i].size(), out[0].size()) << i;  // the keypoints are all still there
    EXPECT_EQ(out[i].num_without_depth, static_cast<int>(out[i].size())) << i;
    EXPECT_TRUE(out[i].depth_map.empty()) << i;
    for (double d : out[i].depths) EXPECT_EQ(d, 0.0);
  }
  frontend->RequestDepth();  // frame 4 would skip
  const FeatureFrame requested = frontend->Process(frame);
  EXPECT_FALSE(requested.depth_skipped);
  EXPECT_EQ(calls, 3);
  EXPECT_TRUE(frontend->Process(frame).depth_skipped);  // the count restarts at the request
  // Sensor depth is never skipped.
  int sensor_calls = 0;
  auto sensor =
      MakeFrontend({.with_segmenter = false, .depth_every = 3, .depth_calls = &sensor_calls});
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(sensor->Process(frame).depth_skipped);
  EXPECT_EQ(sensor_calls, 3);
  for (int bad : {0, 11}) {
    try {
      MakeFrontend({.depth_every = bad});
      ADD_FAILURE() << "depth_every " << bad << " accepted";
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("frontend.depth_every"), std::string::npos);
    }
  }
}

// A failed prediction is retried on the next frame rather than waiting out depth_every.
TEST(FrontendTest, DepthEveryRetriesAFailedPredictionOnTheNextFrame) {
  int calls = 0;
  auto frontend = MakeFrontend({.with_segmenter = false,
                                .depth_fails = true,
                                .depth_every = 3,
                                .depth_sensor = false,
                                .depth_calls = &calls});
  const io::InputFrame frame = TexturedFrame({640, 480});
  for (int i = 0; i < 3; ++i) EXPECT_FALSE(frontend->Process(frame).depth_skipped);
  EXPECT_EQ(calls, 3);
}

// frontend.stagger_depth: with depth and segmentation both on every third frame, the periodic
// depth moves one frame early once, off the segmenter's frames (0 3 6 9 -> depth 0 2 5 8), and
// then keeps every third frame; a back-end request is still served on the next frame. Off, the
// two networks share frames 0 3 6 9. The mask of each frame is the same either way.
TEST(FrontendTest, StaggeredDepthAvoidsTheSegmenterFramesWithoutRunningMoreOften) {
  const auto schedule = [](bool stagger, int request_before) {
    int depth_calls = 0;
    int segmenter_calls = 0;
    auto frontend = MakeFrontend({.segmentation_every = 3,
                                  .segmenter_calls = &segmenter_calls,
                                  .depth_every = 3,
                                  .depth_sensor = false,
                                  .depth_calls = &depth_calls,
                                  .stagger_depth = stagger});
    const io::InputFrame frame = TexturedFrame({640, 480});
    std::string depth, segmented;
    for (int i = 0; i < 12; ++i) {
      if (i == request_before) frontend->RequestDepth();
      const int before = segmenter_calls;
      const FeatureFrame out = frontend->Process(frame);
      if (!out.depth_skipped) depth += std::to_string(i) + " ";
      if (segmenter_calls > before) segmented += std::to_string(i) + " ";
      EXPECT_GT(out.num_removed_dynamic, 0) << i;  // every frame has a mask
    }
    EXPECT_EQ(static_cast<int>(std::count(depth.begin(), depth.end(), ' ')), depth_calls);
    return std::make_pair(depth, segmented);
  };
  EXPECT_EQ(schedule(true, -1),
            std::make_pair(std::string("0 2 5 8 11 "), std::string("0 3 6 9 ")));
  EXPECT_EQ(schedule(false, -1), std::make_pair(std::string("0 3 6 9 "), std::string("0 3 6 9 ")));
  // A request on frame 6 (a segmenter frame) is honoured there; the next periodic depth, due on
  // frame 9 with the segmenter, comes on frame 8.
  EXPECT_EQ(schedule(true, 6).first, "0 2 5 6 8 11 ");
  // Periods that do not divide each other are left alone: moving depth early would only make it
  // more frequent.
  int calls = 0;
  auto uneven = MakeFrontend(
      {.segmentation_every = 2, .depth_every = 3, .depth_sensor = false, .depth_calls = &calls});
  const io::InputFrame frame = TexturedFrame({640, 480});
  for (int i = 0; i < 9; ++i) uneven->Process(frame);
  EXPECT_EQ(calls, 3);
}

// A person who walks right by 40 px per frame index, so a mask tells which frame it came from;
// from call `block_from` on, each call waits for `release` (to hold a segmentation under way).
class WalkingSegmenter : public perception::InstanceSegmenter {
 public:
  WalkingSegmenter(std::atomic<int>* calls, int block_from = 0,
                   std::shared_future<void> release = {})
      : calls_(calls), block_from_(block_from), release_(std::move(release)) {}
  static cv::Rect PersonAt(std::size_t index) {
    return cv::Rect(60 + 40 * static_cast<int>(index), 150, 100, 120);
  }
  std::vector<Instance> Segment(const io::InputFrame& frame) override {
    const int call = ++*calls_;
    if (block_from_ > 0 && call >= block_from_) release_.wait();
    return {testing::RectInstance(frame.image.size(), 0, PersonAt(frame.index))};
  }
  std::string Name() const override { return "walking_seg"; }

 private:
  std::atomic<int>* calls_;
  int block_from_;
  std::shared_future<void> release_;
};

bool Masked(const FeatureFrame& f, const cv::Rect& r) {
  const cv::Point centre(r.x + r.width / 2, r.y + r.height / 2);
  return !f.dynamic_mask.empty() && f.dynamic_mask.at<uchar>(centre) != 0;
}

cv::Mat Dilated(const cv::Mat& mask, int radius) {
  cv::Mat out;
  cv::dilate(
      mask, out,
      cv::getStructuringElement(cv::MORPH_ELLIPSE, cv::Size(2 * radius + 1, 2 * radius + 1)));
  return out;
}

// Sequential mode: the first frame waits for its own mask; a frame due (every third) starts a
// segmentation and still uses the older mask, which the next frame replaces; in between the mask
// grows by carried_mask_growth_px per frame of its age.
TEST(FrontendTest, BackgroundSegmentationAdoptsEachMaskOnTheNextFrame) {
  std::atomic<int> calls{0};
  auto frontend = MakeFrontend(
      {.segmentation_every = 3,
       .carried_mask_growth_px = 4,
       .async_segmentation = true,
       .make_segmenter = [&calls] { return std::make_unique<WalkingSegmenter>(&calls); }});
  io::InputFrame frame = TexturedFrame({640, 480});
  std::vector<FeatureFrame> out;
  for (std::size_t i = 0; i < 7; ++i) {
    frame.index = i;
    out.push_back(frontend->Process(frame));
  }
  EXPECT_EQ(calls, 3);  // frames 0, 3 and 6
  const cv::Rect p0 = WalkingSegmenter::PersonAt(0), p3 = WalkingSegmenter::PersonAt(3);
  EXPECT_TRUE(Masked(out[0], p0));
  EXPECT_FALSE(Masked(out[0], p3));
  EXPECT_EQ(cv::countNonZero(out[1].dynamic_mask != Dilated(out[0].dynamic_mask, 4)), 0);
  EXPECT_EQ(cv::countNonZero(out[3].dynamic_mask != Dilated(out[0].dynamic_mask, 12)), 0);
  EXPECT_TRUE(Masked(out[4], p3));
  EXPECT_FALSE(Masked(out[4], p0));
  EXPECT_GT(out[4].num_removed_dynamic, 0);
}

// Threaded: while a segmentation is under way the next frames do not wait for it; they use the
// last finished mask, grown, and start no second one. Destroying the front end waits for it.
TEST(FrontendTest, BackgroundSegmentationDoesNotHoldUpTheFramesBehindIt) {
  std::atomic<int> calls{0};
  std::promise<void> release;
  std::shared_future<void> released = release.get_future().share();
  auto frontend = MakeFrontend(
      {.threads = 3,
       .carried_mask_growth_px = 4,
       .async_segmentation = true,
       .make_segmenter = [&] { return std::make_unique<WalkingSegmenter>(&calls, 2, released); }});
  io::InputFrame frame = TexturedFrame({640, 480});
  const FeatureFrame first = frontend->Process(frame);  // index 7: waits for its own mask
  ASSERT_TRUE(Masked(first, WalkingSegmenter::PersonAt(7)));
  for (int age = 1; age <= 2; ++age) {
    frame.index = 7 + static_cast<std::size_t>(age);
    auto processed = std::async(std::launch::async, [&] { return frontend->Process(frame); });
    ASSERT_EQ(processed.wait_for(std::chrono::seconds(20)), std::future_status::ready)
        << "frame " << frame.index << " waited for the segmentation under way";
    const FeatureFrame f = processed.get();
    EXPECT_EQ(cv::countNonZero(f.dynamic_mask != Dilated(first.dynamic_mask, 4 * age)), 0);
  }
  EXPECT_EQ(calls, 2);  // the one under way, started on frame 8; none while it runs
  release.set_value();
  frontend.reset();
  EXPECT_EQ(calls, 2);
}

}  // namespace
}  // namespace dropd::frontend
