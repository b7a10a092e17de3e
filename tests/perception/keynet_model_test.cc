// KeyNetModel against the PyTorch reference (scripts/keynet_reference.py, the release's network
// with its state dict loaded strictly), and the internal consistency of the fast paths.

#include <gtest/gtest.h>

#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <random>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keynet_model.h"
#include "keypoint_test_data.h"

namespace dropd::perception {
namespace {

// float32 sums of ~6000 products in a different order (folded BatchNorm, separable blur, OpenCV
// vs PyTorch bilinear weights) differ by ~1e-6 relative; scores are O(100..10000).
constexpr double kRelativeTolerance = 1e-4;

cv::Mat RandomImage(int rows, int cols, unsigned seed) {
  cv::Mat image(rows, cols, CV_32FC1);
  cv::RNG rng(seed);
  rng.fill(image, cv::RNG::UNIFORM, 0.0, 1.0);
  cv::GaussianBlur(image, image, cv::Size(3, 3), 0.8);  // image-like local correlation
  return image;
}

double MaxAbsDiff(const cv::Mat& a, const cv::Mat& b) { return cv::norm(a, b, cv::NORM_INF); }

// Runs the reference script on `image` (CV_32FC1 in [0, 1]) and returns its score map.
cv::Mat PythonScoreMap(const std::filesystem::path& weights, const cv::Mat& image) {
  const std::filesystem::path dir = testing::ScratchDir();
  testing::WriteFloatImage(dir / "image.f32", image);
  const std::string command = std::string("/usr/bin/python3 ") + DROPD_SOURCE_DIR +
                              "/scripts/keynet_reference.py --weights '" + weights.string() +
                              "' --image '" + (dir / "image.f32").string() + "' --out '" +
                              (dir / "score.bin").string() + "'";
  EXPECT_EQ(std::system(command.c_str()), 0) << command;
  return testing::ReadFloatImage(dir / "score.bin");
}

#define REQUIRE_PYTHON_TORCH()                                                \
  if (!testing::PythonTorchAvailable()) {                                     \
    if (testing::InCi()) FAIL() << "/usr/bin/python3 with torch is required"; \
    GTEST_SKIP() << "/usr/bin/python3 with torch not available";              \
  }

void ExpectMatchesReference(const cv::Mat& cpp, const cv::Mat& python, const char* what) {
  ASSERT_EQ(cpp.size(), python.size());
  double max_score = 0.0;
  cv::minMaxLoc(python, nullptr, &max_score);
  const double diff = MaxAbsDiff(cpp, python);
  std::cout << "[ keynet ] " << what << " " << cpp.cols << "x" << cpp.rows
            << ": max |C++ - python| = " << diff << ", max score " << max_score << ", relative "
            << diff / max_score << "\n";
  EXPECT_GT(max_score, 1.0);
  EXPECT_LE(diff, kRelativeTolerance * max_score);
}

TEST(KeyNetModelTest, ScoreMapMatchesPythonReferenceOnRealFrame) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  REQUIRE_PYTHON_TORCH();
  const auto frames = testing::ClipRgbFrames(clip);
  ASSERT_FALSE(frames.empty());
  const cv::Mat gray = testing::LoadGray(frames.front());
  cv::Mat image;
  gray.convertTo(image, CV_32F, 1.0 / 255.0);
  const auto model = KeyNetModel::Load(weights, {});
  ExpectMatchesReference(model->ScoreMap(image), PythonScoreMap(weights, image), "fr1/xyz frame 0");
}

TEST(KeyNetModelTest, ScoreMapMatchesPythonReferenceOnOddSizedCrop) {
  // 203 x 157 is no multiple of 16 and its levels (169 x 130, 140 x 108) exercise every tail path.
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  REQUIRE_PYTHON_TORCH();
  const cv::Mat image = RandomImage(157, 203, 7);
  const auto model = KeyNetModel::Load(weights, {});
  ExpectMatchesReference(model->ScoreMap(image), PythonScoreMap(weights, image), "random crop");
}

TEST(KeyNetModelTest, SimdPathsAndThreadsAgreeWithScalar) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  const cv::Mat image = RandomImage(61, 83, 3);
  const KeyNetWeights w = KeyNetWeights::Load(weights);
  const cv::Mat scalar = KeyNetModel(w, {1, ConvIsa::kScalar}).ScoreMap(image);
  double max_score = 0.0;
  cv::minMaxLoc(scalar, nullptr, &max_score);
  for (const ConvIsa isa : {ConvIsa::kAvx2, ConvIsa::kAvx512}) {
    const KeyNetModel model(w, {1, isa});
    SCOPED_TRACE(KeyNetConv::IsaName(model.isa()));
    EXPECT_LE(MaxAbsDiff(model.ScoreMap(image), scalar), 1e-5 * max_score);
  }
  // Row stripes are independent, so threading changes nothing, bit for bit.
  const KeyNetModel one(w, {1, ConvIsa::kAuto});
  const KeyNetModel two(w, {2, ConvIsa::kAuto});
  EXPECT_EQ(MaxAbsDiff(one.ScoreMap(image), two.ScoreMap(image)), 0.0);
}

// One 10 -> 8 layer with seeded random weights and a random input tensor, and the layer's output
// as a double-precision direct sum: the reference for both convolution paths.
class KeyNetConvTest : public ::testing::Test {
 protected:
  static constexpr int kInChannels = 10;
  static constexpr int kOutChannels = 8;
  static constexpr int kTaps = 25;  // 5 x 5

  void MakeLayerAndInput(unsigned weight_seed, int rows, int cols, int input_seed) {
    layer_.in_channels = kInChannels;
    layer_.out_channels = kOutChannels;
    std::mt19937 rng(weight_seed);
    std::uniform_real_distribution<float> u(-1.0f, 1.0f);
    for (int i = 0; i < kInChannels * kOutChannels * kTaps; ++i) layer_.weights.push_back(u(rng));
    for (int i = 0; i < kOutChannels; ++i) layer_.bias.push_back(u(rng));
    in_.Reset(kInChannels, rows, cols);
    for (int c = 0; c < kInChannels; ++c) {
      cv::Mat plane = in_.Plane(c);
      cv::RNG(input_seed + c).fill(plane, cv::RNG::UNIFORM, -1.0, 1.0);
    }
  }

  // Output channel `o` at (y, x), zero padding outside the input.
  double DirectSum(int o, int y, int x) const {
    double sum = layer_.bias[o];
    for (int c = 0; c < kInChannels; ++c) {
      for (int ky = 0; ky < 5; ++ky) {
        for (int kx = 0; kx < 5; ++kx) {
          const int sy = y + ky - 2;
          const int sx = x + kx - 2;
          if (sy < 0 || sy >= in_.rows() || sx < 0 || sx >= in_.cols()) continue;
          sum += layer_.Weight(o, c, ky, kx) * in_.Plane(c).at<float>(sy, sx);
        }
      }
    }
    return sum;
  }

  // The padding the next layer reads must stay zero behind the last column.
  static void ExpectZeroPaddingBehindRow(const KeyNetTensor& out) {
    EXPECT_EQ(out.data()[static_cast<std::size_t>(out.stride()) * 4 + 2 + out.cols()], 0.0f);
  }

  KeyNetConvLayer layer_;
  KeyNetTensor in_;
};

TEST_F(KeyNetConvTest, ConvolutionMatchesDirectSum) {
  MakeLayerAndInput(/*weight_seed=*/5, /*rows=*/19, /*cols=*/37, /*input_seed=*/0);
  for (const ConvIsa isa : {ConvIsa::kScalar, ConvIsa::kAvx2, ConvIsa::kAvx512}) {
    const KeyNetConv conv(layer_, /*relu=*/false, isa);
    SCOPED_TRACE(KeyNetConv::IsaName(conv.isa()));
    KeyNetTensor out;
    conv.Run(in_, &out);
    for (const auto& [o, y, x] :
         {std::tuple{0, 0, 0}, {3, 18, 36}, {7, 9, 17}, {5, 0, 36}, {1, 18, 0}}) {
      EXPECT_NEAR(out.Plane(o).at<float>(y, x), DirectSum(o, y, x), 1e-4)
          << o << " " << y << " " << x;
    }
    ExpectZeroPaddingBehindRow(out);
  }
}

#define REQUIRE_WINOGRAD()                                                    \
  if (!KeyNetWinograd::Available()) {                                         \
    GTEST_SKIP() << "this CPU has no AVX-512: the Winograd path is not used"; \
  }

TEST_F(KeyNetConvTest, WinogradConvolutionMatchesDirectSum) {
  // 200 columns: Winograd does 128 + 64 (both register-block widths), the direct kernel the last
  // 16; 23 rows exercise the ring of transformed rows past its wrap. Against a double-precision
  // direct sum at the corners, the Winograd / direct seam and inside, and everywhere against the
  // direct kernel.
  REQUIRE_WINOGRAD();
  MakeLayerAndInput(/*weight_seed=*/11, /*rows=*/23, /*cols=*/200, /*input_seed=*/100);
  const KeyNetConv winograd(layer_, /*relu=*/false, ConvIsa::kAvx512, /*winograd=*/true);
  const KeyNetConv direct(layer_, /*relu=*/false, ConvIsa::kAvx512, /*winograd=*/false);
  ASSERT_TRUE(winograd.uses_winograd());
  ASSERT_FALSE(direct.uses_winograd());
  KeyNetTensor out;
  KeyNetTensor reference;
  winograd.Run(in_, &out);
  direct.Run(in_, &reference);
  for (const auto& [o, y, x] : {std::tuple{0, 0, 0},
                                {7, 22, 199},
                                {3, 11, 127},
                                {4, 11, 128},
                                {5, 0, 191},
                                {6, 22, 192},
                                {2, 21, 63},
                                {1, 1, 64}}) {
    EXPECT_NEAR(out.Plane(o).at<float>(y, x), DirectSum(o, y, x), 1e-4)
        << o << " " << y << " " << x;
  }
  for (int o = 0; o < kOutChannels; ++o) {
    EXPECT_LE(MaxAbsDiff(out.Plane(o), reference.Plane(o)), 1e-4) << o;
  }
  ExpectZeroPaddingBehindRow(out);
}

TEST(KeyNetModelTest, WinogradScoreMapEqualsDirectOnRealFrame) {
  // The optimised network against the straightforward one (direct 5x5 sums) on a real 640 x 480
  // frame: the whole score map, all three internal levels.
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  DROPD_REQUIRE_DATA(clip, kTumFr1XyzClip);
  REQUIRE_WINOGRAD();
  const auto frames = testing::ClipRgbFrames(clip);
  ASSERT_FALSE(frames.empty());
  const cv::Mat gray = testing::LoadGray(frames.back());
  const KeyNetWeights w = KeyNetWeights::Load(weights);
  KeyNetModel::Options direct_options;
  direct_options.winograd = false;
  const cv::Mat fast = KeyNetModel(w, {}).ScoreMap(gray);
  const cv::Mat direct = KeyNetModel(w, direct_options).ScoreMap(gray);
  double max_score = 0.0;
  cv::minMaxLoc(direct, nullptr, &max_score);
  const double diff = MaxAbsDiff(fast, direct);
  std::cout << "[ keynet ] Winograd vs direct, last clip frame: max diff " << diff << ", max score "
            << max_score << "\n";
  EXPECT_GT(max_score, 1.0);
  EXPECT_LE(diff, 1e-5 * max_score);
}

TEST(KeyNetModelTest, LevelSizesFollowPythonFloorDivision) {
  EXPECT_EQ(KeyNetModel::PyrDownSize({640, 480}), cv::Size(533, 400));
  EXPECT_EQ(KeyNetModel::PyrDownSize({533, 400}), cv::Size(444, 333));
  EXPECT_EQ(KeyNetModel::PyrDownSize({444, 333}), cv::Size(370, 277));
  EXPECT_EQ(KeyNetModel::PyrDownSize({6, 12}), cv::Size(5, 10));
  EXPECT_EQ(KeyNetModel::PyrDownSize({640, 480}, 1.44), cv::Size(444, 333));
}

TEST(KeyNetModelTest, RejectsUnusableImages) {
  DROPD_REQUIRE_MODEL(weights, kKeyNetModel);
  const auto model = KeyNetModel::Load(weights, {});
  EXPECT_THROW(model->ScoreMap(cv::Mat()), InputError);
  EXPECT_THROW(model->ScoreMap(cv::Mat(4, 4, CV_32FC1, 0.5f)), InputError);
  EXPECT_THROW(model->ScoreMap(cv::Mat(32, 32, CV_8UC3, cv::Scalar::all(3))), InputError);
}

}  // namespace
}  // namespace dropd::perception
