// TorchPickleReader and KeyNetWeights on the real Key.Net release checkpoint. Expected values were
// printed by torch.load in Debian's python3-torch 1.13:
//   sd = torch.load('keynet_pytorch.pth', map_location='cpu')['state_dict']
//   for k, v in sd.items(): f = v.double().flatten(); print(k, v.shape, f[0], f[-1], f.sum())

#include <gtest/gtest.h>

#include <cmath>
#include <fstream>
#include <iterator>
#include <random>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/keynet_weights.h"
#include "dropd/perception/torch_pickle_reader.h"

namespace dropd::perception {
namespace {

struct Expected {
  const char* name;
  std::vector<std::int64_t> shape;
  double first;
  double last;
  double sum;
};

const std::vector<Expected>& ExpectedTensors() {
  static const std::vector<Expected> kTensors = {
      {"feature_extractor.lb_block.conv0.0.weight",
       {8, 10, 5, 5},
       -0.876214862,
       -1.14174891,
       -432.933086},
      {"feature_extractor.lb_block.conv0.0.bias", {8}, -0.136871785, 0.995992959, -0.669627488},
      {"feature_extractor.lb_block.conv0.1.weight", {8}, 1.92281282, -0.373557925, 7.1351746},
      {"feature_extractor.lb_block.conv0.1.bias", {8}, -0.164512873, -1.11250007, -6.83470106},
      {"feature_extractor.lb_block.conv0.1.running_mean",
       {8},
       -0.139156416,
       0.986038208,
       -0.688763842},
      {"feature_extractor.lb_block.conv0.1.running_var", {8}, 0.175673872, 0.16524446, 1.41658947},
      {"feature_extractor.lb_block.conv0.1.num_batches_tracked", {}, 2340, 2340, 2340},
      {"feature_extractor.lb_block.conv1.0.weight",
       {8, 8, 5, 5},
       0.79292655,
       0.966668069,
       -106.246256},
      {"feature_extractor.lb_block.conv1.0.bias", {8}, 0.00748968404, 0.0058585098, 0.158189431},
      {"feature_extractor.lb_block.conv1.1.weight", {8}, 2.22137761, -0.172856778, 4.09105685},
      {"feature_extractor.lb_block.conv1.1.bias", {8}, -1.42660749, -1.31678224, -3.8508842},
      {"feature_extractor.lb_block.conv1.1.running_mean", {8}, -2.97647595, 6.5503664, -2.98616672},
      {"feature_extractor.lb_block.conv1.1.running_var", {8}, 501.062347, 1289.40564, 16680.5126},
      {"feature_extractor.lb_block.conv1.1.num_batches_tracked", {}, 2340, 2340, 2340},
      {"feature_extractor.lb_block.conv2.0.weight",
       {8, 8, 5, 5},
       0.976820111,
       -0.554918051,
       307.435391},
      {"feature_extractor.lb_block.conv2.0.bias", {8}, 0.10611131, -0.00834896695, 0.230259143},
      {"feature_extractor.lb_block.conv2.1.weight", {8}, 0.279723734, 2.33483148, 8.70719708},
      {"feature_extractor.lb_block.conv2.1.bias", {8}, -1.2077111, -1.11346424, -8.99658304},
      {"feature_extractor.lb_block.conv2.1.running_mean", {8}, 74.648819, -7.98157501, 92.5995121},
      {"feature_extractor.lb_block.conv2.1.running_var", {8}, 303.612732, 191.975113, 2716.01187},
      {"feature_extractor.lb_block.conv2.1.num_batches_tracked", {}, 2340, 2340, 2340},
      {"last_conv.0.weight", {1, 24, 5, 5}, 1.0954442, 1.10471606, 661.81038},
      {"last_conv.0.bias", {1}, 1.1235435, 1.1235435, 1.1235435},
  };
  return kTensors;
}

std::string ReadBytes(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  return {std::istreambuf_iterator<char>(in), std::istreambuf_iterator<char>()};
}

TEST(KeyNetPickleReaderTest, LoadsAllTensorsOfTheReleaseWithPythonValues) {
  DROPD_REQUIRE_MODEL(path, kKeyNetModel);
  const TorchStateDict state = TorchPickleReader::ReadStateDict(path);
  ASSERT_EQ(state.size(), 23u);
  for (const Expected& e : ExpectedTensors()) {
    SCOPED_TRACE(e.name);
    const auto it = state.find(e.name);
    ASSERT_NE(it, state.end());
    const TorchTensor& t = it->second;
    EXPECT_EQ(t.shape, e.shape);
    ASSERT_EQ(static_cast<std::int64_t>(t.values.size()), t.numel());
    // Python printed 9 significant digits of the float32 values.
    const auto close = [](double a, double b) {
      return std::abs(a - b) <= 1e-7 * std::max(1.0, std::abs(b));
    };
    EXPECT_TRUE(close(t.values.front(), e.first)) << t.values.front() << " vs " << e.first;
    EXPECT_TRUE(close(t.values.back(), e.last)) << t.values.back() << " vs " << e.last;
    double sum = 0.0;
    for (const float v : t.values) sum += v;
    EXPECT_NEAR(sum, e.sum, 1e-5 * std::max(1.0, std::abs(e.sum)));
  }
  EXPECT_EQ(state.at("feature_extractor.lb_block.conv0.0.weight").dtype, "float32");
  EXPECT_EQ(state.at("last_conv.0.bias").dtype, "float32");
  EXPECT_EQ(state.at("feature_extractor.lb_block.conv1.1.num_batches_tracked").dtype, "int64");
}

TEST(KeyNetPickleReaderTest, EveryTruncationIsAModelError) {
  DROPD_REQUIRE_MODEL(path, kKeyNetModel);
  const std::string bytes = ReadBytes(path);
  ASSERT_GT(bytes.size(), 1000u);
  int cuts = 0;
  // Every prefix is invalid: the optimizer's storages sit at the very end of the file.
  for (std::size_t length = 0; length < bytes.size(); length += (length < 9000 ? 7 : 331)) {
    EXPECT_THROW(
        TorchPickleReader::ParseStateDict(std::string_view(bytes).substr(0, length), "cut"),
        ModelError)
        << "prefix of " << length << " bytes";
    ++cuts;
  }
  EXPECT_THROW(
      TorchPickleReader::ParseStateDict(std::string_view(bytes).substr(0, bytes.size() - 1), "cut"),
      ModelError);
  EXPECT_GT(cuts, 1000);
}

TEST(KeyNetPickleReaderTest, FlippedBytesGiveModelErrorOrTensorsNeverACrash) {
  DROPD_REQUIRE_MODEL(path, kKeyNetModel);
  const std::string bytes = ReadBytes(path);
  std::mt19937 rng(20240611);
  // The pickles are the first ~8.8 kB; flipping there exercises the interpreter, beyond it the
  // data.
  std::uniform_int_distribution<std::size_t> in_pickles(0, 8800);
  std::uniform_int_distribution<std::size_t> anywhere(0, bytes.size() - 1);
  std::uniform_int_distribution<int> bit(0, 7);
  int errors = 0;
  int parsed = 0;
  for (int trial = 0; trial < 600; ++trial) {
    std::string corrupt = bytes;
    const int flips = 1 + trial % 4;
    for (int f = 0; f < flips; ++f) {
      const std::size_t at = trial % 2 == 0 ? in_pickles(rng) : anywhere(rng);
      corrupt[at] = static_cast<char>(corrupt[at] ^ (1 << bit(rng)));
    }
    try {
      const TorchStateDict state = TorchPickleReader::ParseStateDict(corrupt, "flipped");
      for (const auto& [name, tensor] : state) {
        ASSERT_EQ(static_cast<std::int64_t>(tensor.values.size()), tensor.numel()) << name;
      }
      ++parsed;
    } catch (const ModelError&) {
      ++errors;
    }
  }
  std::cout << "[ fuzz ] 600 corrupted copies: " << errors << " ModelError, " << parsed
            << " parsed (flips in tensor data or strings)\n";
  EXPECT_GT(errors, 50);
  EXPECT_GT(parsed, 50);
}

TEST(KeyNetPickleReaderTest, RejectsOtherFilesWithModelError) {
  EXPECT_THROW(TorchPickleReader::ParseStateDict("", "empty"), ModelError);
  EXPECT_THROW(TorchPickleReader::ParseStateDict("not a checkpoint at all", "text"), ModelError);
  try {
    TorchPickleReader::ParseStateDict(std::string("PK\x03\x04 zip archive", 16), "model.pt");
    FAIL() << "zip archive accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("_use_new_zipfile_serialization=False"),
              std::string::npos);
  }
  EXPECT_THROW(TorchPickleReader::ReadStateDict("/nonexistent/keynet.pth"), ModelError);
}

TEST(KeyNetWeightsTest, FoldsBatchNormIntoTheConvolutions) {
  DROPD_REQUIRE_MODEL(path, kKeyNetModel);
  const TorchStateDict state = TorchPickleReader::ReadStateDict(path);
  const KeyNetWeights weights = KeyNetWeights::FromStateDict(state, path.string());
  const auto& raw_w = state.at("feature_extractor.lb_block.conv1.0.weight").values;
  const auto& raw_b = state.at("feature_extractor.lb_block.conv1.0.bias").values;
  const auto& gamma = state.at("feature_extractor.lb_block.conv1.1.weight").values;
  const auto& beta = state.at("feature_extractor.lb_block.conv1.1.bias").values;
  const auto& mean = state.at("feature_extractor.lb_block.conv1.1.running_mean").values;
  const auto& var = state.at("feature_extractor.lb_block.conv1.1.running_var").values;
  for (int o = 0; o < 8; ++o) {
    const double scale = gamma[o] / std::sqrt(var[o] + 1e-5);
    EXPECT_NEAR(weights.learnable[1].bias[o], (raw_b[o] - mean[o]) * scale + beta[o], 1e-5);
    // weight [o][3][2][4]
    const std::size_t i = ((static_cast<std::size_t>(o) * 8 + 3) * 5 + 2) * 5 + 4;
    EXPECT_NEAR(weights.learnable[1].Weight(o, 3, 2, 4), raw_w[i] * scale, 1e-6);
  }
  EXPECT_EQ(weights.learnable[0].in_channels, 10);
  EXPECT_EQ(weights.last.in_channels, 24);
  EXPECT_EQ(weights.last.out_channels, 1);
  EXPECT_FLOAT_EQ(weights.last.bias[0], 1.1235435f);  // no BatchNorm after last_conv
}

TEST(KeyNetWeightsTest, MissingOrMisshapenTensorIsAModelError) {
  DROPD_REQUIRE_MODEL(path, kKeyNetModel);
  TorchStateDict state = TorchPickleReader::ReadStateDict(path);
  TorchStateDict missing = state;
  missing.erase("feature_extractor.lb_block.conv2.1.running_var");
  EXPECT_THROW(KeyNetWeights::FromStateDict(missing, "missing"), ModelError);
  TorchStateDict reshaped = state;
  reshaped["last_conv.0.weight"].shape = {1, 16, 5, 5};
  try {
    KeyNetWeights::FromStateDict(reshaped, "reshaped");
    FAIL() << "wrong shape accepted";
  } catch (const ModelError& e) {
    EXPECT_NE(std::string(e.what()).find("[1,16,5,5]"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace dropd::perception
