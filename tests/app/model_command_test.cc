// `dropd model resize-yolo`: writes the rewritten YOLO copy (byte-identical to the script's, which
// the perception tests check; here: it loads and has the new size), and refuses bad sizes, other
// models and the shared models folder with exit code 2 and a message naming the problem.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/onnx_model_info.h"

namespace dropd {
namespace {

using dropd::testing::Quote;
using dropd::testing::RunDropd;
using ::testing::HasSubstr;

TEST(ModelCommandTest, ResizeYoloWritesACopyAtTheNewSize) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  const auto dir = dropd::testing::ScratchDir();
  const auto output = dir / "yolo-320x256.onnx";
  const auto result = RunDropd("model resize-yolo --input " + Quote(model.string()) +
                                   " --width 320 --height 256 --output " + Quote(output.string()),
                               dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("640x640 (8400 anchors) -> 320x256 (1680 anchors)"));
  const auto info = perception::ReadOnnxModelInfo(output.string());
  ASSERT_EQ(info.inputs.size(), 1u);
  EXPECT_EQ(info.inputs[0].shape, (std::vector<int64_t>{1, 256, 320, 3}));
}

TEST(ModelCommandTest, ResizeYoloRefusesBadRequests) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_MODEL(fastdepth, kFastDepthModel);
  const auto dir = dropd::testing::ScratchDir();
  const std::string out = " --output " + Quote((dir / "x.onnx").string());
  const auto odd = RunDropd("model resize-yolo --size 300" + out, dir);
  EXPECT_EQ(odd.exit_code, 2);
  EXPECT_THAT(odd.err, HasSubstr("'--width': must be a multiple of 32"));
  const auto other = RunDropd("model resize-yolo --input " + Quote(fastdepth.string()) + out, dir);
  EXPECT_EQ(other.exit_code, 2);
  EXPECT_THAT(other.err, HasSubstr("not DropD's NHWC YOLO-seg layout"));
  const auto shared = RunDropd("model resize-yolo --input " + Quote(model.string()) + " --output " +
                                   Quote((model.parent_path() / "x.onnx").string()),
                               dir);
  EXPECT_EQ(shared.exit_code, 2);
  EXPECT_THAT(shared.err, HasSubstr("next to the source model"));
  EXPECT_FALSE(std::filesystem::exists(dir / "x.onnx"));
}

}  // namespace
}  // namespace dropd
