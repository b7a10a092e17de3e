// ScaledDepthEstimator: raw, global and per-frame oracle scaling, on a fake inner estimator with a
// known answer and on FastDepth with the real fr1/xyz sensor depth.

#include <gtest/gtest.h>

#include <cmath>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/network_depth_estimator.h"
#include "dropd/perception/scaled_depth_estimator.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

// Returns a fixed prediction regardless of the frame.
class FixedDepth : public DepthEstimator {
 public:
  explicit FixedDepth(cv::Mat depth) : depth_(std::move(depth)) {}
  cv::Mat Estimate(const io::InputFrame&) override { return depth_.clone(); }
  std::string Name() const override { return "fixed"; }

 private:
  cv::Mat depth_;
};

ScaledDepthEstimator::Options Strategy(const std::string& name, double scale = 1.0) {
  ScaledDepthEstimator::Options options;
  options.strategy = name;
  options.global_scale = scale;
  options.min_oracle_pixels = 1;
  return options;
}

io::InputFrame FrameWithDepth(const cv::Mat& depth) {
  io::InputFrame frame;
  frame.image = cv::Mat(depth.size(), CV_8UC3, cv::Scalar::all(0));
  frame.depth = depth;
  return frame;
}

const cv::Mat kPrediction = (cv::Mat_<float>(1, 4) << 1.0f, 2.0f, 0.0f, 4.0f);

TEST(ScaledDepthEstimatorTest, RawAndGlobal) {
  ScaledDepthEstimator raw(std::make_unique<FixedDepth>(kPrediction), Strategy("raw"));
  EXPECT_EQ(cv::norm(raw.Estimate({}), kPrediction, cv::NORM_INF), 0.0);
  EXPECT_EQ(raw.Name(), "fixed");
  ScaledDepthEstimator global(std::make_unique<FixedDepth>(kPrediction), Strategy("global", 0.5));
  const cv::Mat expected = (cv::Mat_<float>(1, 4) << 0.5f, 1.0f, 0.0f, 2.0f);
  EXPECT_EQ(cv::norm(global.Estimate({}), expected, cv::NORM_INF), 0.0);
  EXPECT_EQ(global.Name(), "fixed+global");
  EXPECT_DOUBLE_EQ(global.last_scale(), 0.5);
}

TEST(ScaledDepthEstimatorTest, OracleUsesTheMedianRatioOverCommonValidPixels) {
  // Ratios sensor/pred over pixels valid in both: 3/1, 5/2, (pred hole), 8/4 -> median 2.5.
  const cv::Mat sensor = (cv::Mat_<float>(1, 4) << 3.0f, 5.0f, 7.0f, 8.0f);
  ScaledDepthEstimator oracle(std::make_unique<FixedDepth>(kPrediction), Strategy("oracle"));
  const cv::Mat depth = oracle.Estimate(FrameWithDepth(sensor));
  EXPECT_DOUBLE_EQ(oracle.last_scale(), 2.5);
  EXPECT_FLOAT_EQ(depth.at<float>(0, 1), 5.0f);
  EXPECT_EQ(depth.at<float>(0, 2), 0.0f);
  int pixels = 0;
  EXPECT_DOUBLE_EQ(MedianDepthRatio(sensor, depth, &pixels), 1.0);
  EXPECT_EQ(pixels, 3);
}

TEST(ScaledDepthEstimatorTest, OracleNeedsSensorDepth) {
  ScaledDepthEstimator oracle(std::make_unique<FixedDepth>(kPrediction), Strategy("oracle"));
  io::InputFrame frame;
  frame.image = cv::Mat(1, 4, CV_8UC3, cv::Scalar::all(0));
  EXPECT_THROW(oracle.Estimate(frame), InputError);
}

TEST(ScaledDepthEstimatorTest, OracleLeavesFramesWithTooFewPixelsUnscaled) {
  ScaledDepthEstimator::Options options = Strategy("oracle");
  options.min_oracle_pixels = 10;
  ScaledDepthEstimator oracle(std::make_unique<FixedDepth>(kPrediction), options);
  const cv::Mat depth = oracle.Estimate(FrameWithDepth(cv::Mat(1, 4, CV_32F, cv::Scalar(1.0f))));
  EXPECT_TRUE(std::isnan(oracle.last_scale()));
  EXPECT_EQ(cv::norm(depth, kPrediction, cv::NORM_INF), 0.0);
}

TEST(ScaledDepthEstimatorTest, OptionsCheck) {
  EXPECT_THROW(Strategy("median").Check(), ConfigError);
  EXPECT_THROW(Strategy("global", 0.0).Check(), ConfigError);
  EXPECT_THROW(ScaledDepthEstimator(nullptr, Strategy("raw")), ConfigError);
}

TEST(ScaledDepthEstimatorTest, OracleFastDepthOnTumHasMedianRatioOne) {
  DROPD_REQUIRE_MODEL(model, kFastDepthModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  NetworkDepthEstimator::Options fast = FastDepthOptions("");
  fast.model_path = model.string();
  ScaledDepthEstimator::Options options;
  options.strategy = "oracle";
  ScaledDepthEstimator oracle(std::make_unique<NetworkDepthEstimator>(fast), options);
  EXPECT_EQ(oracle.Name(), "fastdepth+oracle");
  const io::InputFrame frame = ::dropd::testing::LoadTumFrame(clip, 10);
  ASSERT_TRUE(frame.has_depth());
  const cv::Mat depth = oracle.Estimate(frame);
  // FastDepth predicts about 2x too far on this clip (shared/README.md: median ratio ~0.52).
  EXPECT_GT(oracle.last_scale(), 0.3);
  EXPECT_LT(oracle.last_scale(), 0.9);
  int pixels = 0;
  EXPECT_NEAR(MedianDepthRatio(frame.depth, depth, &pixels), 1.0, 1e-5);
  EXPECT_GT(pixels, 100000);
}

}  // namespace
}  // namespace dropd::perception
