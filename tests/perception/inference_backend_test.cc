// InferenceBackend: ONNX signature parsing, OpenCV DNN and libtorch execution on the real model
// files, and ModelError / ConfigError / InputError for bad files, devices and tensors.

#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/inference_backend.h"
#include "dropd/perception/onnx_model_info.h"
#include "dropd/perception/opencv_dnn_backend.h"
#include "dropd/perception/tensor_utils.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::ScratchDir;
using ::dropd::testing::WriteFile;
using ::dropd::testing::WriteTruncatedCopy;

cv::Mat ZeroTensor(std::vector<int> sizes) {
  return cv::Mat(static_cast<int>(sizes.size()), sizes.data(), CV_32F, cv::Scalar(0));
}

TEST(OnnxModelInfoTest, ReadsFastDepthSignature) {
  DROPD_REQUIRE_MODEL(path, kFastDepthModel);
  const OnnxModelInfo info = ReadOnnxModelInfo(path.string());
  EXPECT_EQ(info.opset, 11);
  ASSERT_EQ(info.inputs.size(), 1u);
  EXPECT_EQ(info.inputs[0].name, "input_0");
  EXPECT_EQ(info.inputs[0].shape, (std::vector<int64_t>{1, 3, 224, 224}));
  ASSERT_EQ(info.outputs.size(), 1u);
  EXPECT_EQ(info.outputs[0].shape, (std::vector<int64_t>{1, 1, 224, 224}));
  EXPECT_GT(info.num_nodes, 100);
}

TEST(OnnxModelInfoTest, ReadsYoloSegSignature) {
  DROPD_REQUIRE_MODEL(path, kYoloSegModel);
  const OnnxModelInfo info = ReadOnnxModelInfo(path.string());
  ASSERT_EQ(info.inputs.size(), 1u);
  EXPECT_EQ(info.inputs[0].shape, (std::vector<int64_t>{1, 640, 640, 3}));
  ASSERT_EQ(info.outputs.size(), 2u);
  EXPECT_EQ(info.outputs[0].shape, (std::vector<int64_t>{1, 116, 8400}));
  EXPECT_EQ(info.outputs[1].shape, (std::vector<int64_t>{1, 160, 160, 32}));
}

TEST(OnnxModelInfoTest, BadFilesGiveModelError) {
  DROPD_REQUIRE_MODEL(path, kFastDepthModel);
  const auto dir = ScratchDir();
  const auto truncated = dir / "truncated.onnx";
  WriteTruncatedCopy(path, truncated, std::filesystem::file_size(path) / 2);
  EXPECT_THROW(ReadOnnxModelInfo(truncated.string()), ModelError);
  EXPECT_THROW(ReadOnnxModelInfo((dir / "missing.onnx").string()), ModelError);
  EXPECT_THROW(ReadOnnxModelInfo(WriteFile(dir / "empty.onnx", "").string()), ModelError);
  EXPECT_THROW(ReadOnnxModelInfo(WriteFile(dir / "text.onnx", "not a model\n").string()),
               ModelError);
}

TEST(OpencvDnnBackendTest, RunsFastDepthWithDeclaredShapes) {
  DROPD_REQUIRE_MODEL(path, kFastDepthModel);
  OpencvDnnBackend backend(BackendOptions{});
  backend.Load(path.string());
  ASSERT_EQ(backend.Outputs().size(), 1u);
  const auto outputs = backend.Run({ZeroTensor({1, 3, 224, 224})});
  ASSERT_EQ(outputs.size(), 1u);
  EXPECT_EQ(TensorShape(outputs[0]), (std::vector<int64_t>{1, 1, 224, 224}));
  // A constant black image still gives finite depth everywhere.
  EXPECT_TRUE(cv::checkRange(outputs[0]));
}

TEST(OpencvDnnBackendTest, WrongTensorShapeGivesInputError) {
  DROPD_REQUIRE_MODEL(path, kFastDepthModel);
  OpencvDnnBackend backend(BackendOptions{});
  backend.Load(path.string());
  EXPECT_THROW(backend.Run({ZeroTensor({1, 3, 200, 224})}), InputError);
  EXPECT_THROW(backend.Run({}), InputError);
}

TEST(OpencvDnnBackendTest, TruncatedOrMissingModelGivesModelError) {
  DROPD_REQUIRE_MODEL(path, kYoloSegModel);
  const auto dir = ScratchDir();
  const auto truncated = dir / "yolo_truncated.onnx";
  WriteTruncatedCopy(path, truncated, std::filesystem::file_size(path) - 1000);
  OpencvDnnBackend backend(BackendOptions{});
  EXPECT_THROW(backend.Load(truncated.string()), ModelError);
  EXPECT_THROW(backend.Load((dir / "nope.onnx").string()), ModelError);
}

TEST(OpencvDnnBackendTest, CudaWithoutCudaBuildGivesConfigError) {
  DROPD_REQUIRE_MODEL(path, kFastDepthModel);
  if (OpencvDnnBackend::CudaAvailable()) GTEST_SKIP() << "this OpenCV has CUDA DNN";
  BackendOptions options;
  options.device = "cuda";
  OpencvDnnBackend backend(options);
  try {
    backend.Load(path.string());
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "backend.device");
  }
}

TEST(BackendOptionsTest, CheckNamesTheKey) {
  BackendOptions options;
  options.kind = "tensorrt";
  try {
    options.Check("depth.backend");
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "depth.backend.kind");
  }
  options = {};
  options.device = "tpu";
  EXPECT_THROW(options.Check(), ConfigError);
  options = {};
  options.num_threads = -1;
  EXPECT_THROW(options.Check(), ConfigError);
  EXPECT_NO_THROW(BackendOptions{}.Check());
}

TEST(BackendOptionsTest, KindFromExtension) {
  EXPECT_EQ(BackendKindForModel("a/b/model.onnx"), "opencv");
  EXPECT_EQ(BackendKindForModel("model.PT"), "torch");
  EXPECT_EQ(BackendKindForModel("model.bin"), "");
  BackendOptions torch;
  torch.kind = "torch";
#ifdef DROPD_HAVE_TORCH
  EXPECT_EQ(MakeInferenceBackend(torch)->Name(), "torch");
#else
  EXPECT_THROW(MakeInferenceBackend(torch), ConfigError);
#endif
  EXPECT_EQ(MakeInferenceBackend(BackendOptions{})->Name(), "opencv");
}

#ifdef DROPD_HAVE_TORCH
constexpr const char* kAlikeTiny = "alike/torchscript/alike-t.pt";

TEST(TorchScriptBackendTest, RunsAlikeTinyExport) {
  DROPD_REQUIRE_MODEL(path, kAlikeTiny);
  // Through the factory, which loads the libtorch plugin.
  const auto backend = MakeInferenceBackend(BackendOptions{"torch", "cpu", 0});
  backend->Load(path.string());
  ASSERT_EQ(backend->Inputs().size(), 1u);
  EXPECT_TRUE(backend->Outputs().empty());  // TorchScript has no static shapes
  const auto outputs = backend->Run({ZeroTensor({1, 3, 64, 96})});
  ASSERT_EQ(outputs.size(), 1u);
  // ALIKE-t: 64 descriptor channels + 1 score map at the input resolution (SOURCE.txt).
  EXPECT_EQ(TensorShape(outputs[0]), (std::vector<int64_t>{1, 65, 64, 96}));
  ASSERT_EQ(backend->Outputs().size(), 1u);
  EXPECT_EQ(backend->Outputs()[0].shape, (std::vector<int64_t>{1, 65, 64, 96}));
}

TEST(TorchScriptBackendTest, TruncatedOrMissingFileGivesModelError) {
  DROPD_REQUIRE_MODEL(path, kAlikeTiny);
  const auto dir = ScratchDir();
  const auto truncated = dir / "alike_truncated.pt";
  WriteTruncatedCopy(path, truncated, std::filesystem::file_size(path) / 2);
  const auto backend = MakeInferenceBackend(BackendOptions{"torch", "cpu", 0});
  EXPECT_THROW(backend->Load(truncated.string()), ModelError);
  EXPECT_THROW(backend->Load((dir / "missing.pt").string()), ModelError);
  EXPECT_THROW(backend->Load(WriteFile(dir / "text.pt", "hello").string()), ModelError);
}

TEST(TorchScriptBackendTest, CudaWithoutCudaGivesConfigError) {
  DROPD_REQUIRE_MODEL(path, kAlikeTiny);
  const auto backend = MakeInferenceBackend(BackendOptions{"torch", "cuda", 0});
  try {
    backend->Load(path.string());
    GTEST_SKIP() << "this libtorch has CUDA and sees a device";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "backend.device");
  }
}
#else
TEST(TorchScriptBackendTest, NeedsALibtorchBuild) { DROPD_REQUIRE_LIBTORCH_BUILD(); }
#endif

}  // namespace
}  // namespace dropd::perception
