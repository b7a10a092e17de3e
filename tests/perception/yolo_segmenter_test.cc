// YoloSegmenter with the real YOLOv8n-seg model on OpenCV's sample images: the footballer and the
// ball in messi5.jpg, pedestrians in vtest.avi, masks confined to their boxes.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/perception/coco_classes.h"
#include "dropd/perception/yolo_segmenter.h"
#include "perception/perception_test_util.h"

namespace dropd::perception {
namespace {

using ::dropd::testing::FrameFromImage;

const int kPerson = *CocoClassId("person");
const int kSportsBall = *CocoClassId("sports ball");

YoloSegmenter::Options OptionsFor(const std::filesystem::path& model) {
  YoloSegmenter::Options options;
  options.model_path = model.string();
  return options;
}

// Every mask pixel lies inside the box, and the mask covers `min`..`max` of the box area.
void ExpectMaskInsideBox(const Instance& instance, cv::Size image_size, double min, double max) {
  ASSERT_EQ(instance.mask.size(), image_size);
  ASSERT_EQ(instance.mask.type(), CV_8UC1);
  cv::Mat outside = instance.mask.clone();
  outside(instance.box).setTo(0);
  EXPECT_EQ(cv::countNonZero(outside), 0) << "mask pixels outside box " << instance.box;
  const double fraction =
      cv::countNonZero(instance.mask(instance.box)) / static_cast<double>(instance.box.area());
  EXPECT_GT(fraction, min) << "class " << instance.class_id << " box " << instance.box;
  EXPECT_LT(fraction, max) << "class " << instance.class_id << " box " << instance.box;
}

const Instance* Best(const std::vector<Instance>& instances, int class_id) {
  const Instance* best = nullptr;
  for (const auto& instance : instances) {
    if (instance.class_id == class_id && (!best || instance.score > best->score)) best = &instance;
  }
  return best;
}

TEST(YoloSegmenterTest, FindsThePlayerAndTheBallInMessi) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const cv::Mat image = cv::imread(image_path.string());
  YoloSegmenter segmenter(OptionsFor(model));
  EXPECT_EQ(segmenter.layout().num_anchors, 8400);
  EXPECT_TRUE(segmenter.layout().boxes_normalized);
  EXPECT_TRUE(segmenter.layout().protos_nhwc);
  const auto instances = segmenter.Segment(FrameFromImage(image, image_path.string()));
  const Instance* person = Best(instances, kPerson);
  ASSERT_NE(person, nullptr);
  // The reference evaluation in SOURCE.txt gives person 0.81, sports ball 0.95.
  EXPECT_GT(person->score, 0.6f);
  EXPECT_TRUE(person->box.contains({260, 180})) << person->box;  // the torso
  EXPECT_GT(person->box.width, 250);
  EXPECT_GT(person->box.height, 200);
  ExpectMaskInsideBox(*person, image.size(), 0.25, 0.9);
  EXPECT_NE(person->mask.at<uint8_t>(180, 260), 0);  // the torso is in the mask

  const Instance* ball = Best(instances, kSportsBall);
  ASSERT_NE(ball, nullptr);
  EXPECT_GT(ball->score, 0.8f);
  EXPECT_TRUE(ball->box.contains({362, 312})) << ball->box;
  EXPECT_LT(ball->box.width, 80);
  ExpectMaskInsideBox(*ball, image.size(), 0.5, 0.98);  // a disc fills pi/4 of its box
}

TEST(YoloSegmenterTest, FindsPedestriansInVtest) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(video_path, "vtest.avi");
  cv::VideoCapture video(video_path.string());
  ASSERT_TRUE(video.isOpened());
  YoloSegmenter segmenter(OptionsFor(model));
  for (int index : {0, 200}) {
    video.set(cv::CAP_PROP_POS_FRAMES, index);
    cv::Mat frame;
    ASSERT_TRUE(video.read(frame));
    const auto instances = segmenter.Segment(FrameFromImage(frame));
    int people = 0;
    for (const auto& instance : instances) {
      if (instance.class_id != kPerson) continue;
      ++people;
      ExpectMaskInsideBox(instance, frame.size(), 0.15, 0.95);
      EXPECT_GT(instance.box.height, instance.box.width) << "pedestrians stand upright";
    }
    EXPECT_GE(people, 3) << "frame " << index;  // at least three pedestrians are fully visible
  }
}

TEST(YoloSegmenterTest, ClassFilterAndScoreThreshold) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_SAMPLE(image_path, "messi5.jpg");
  const cv::Mat image = cv::imread(image_path.string());
  YoloSegmenter::Options options = OptionsFor(model);
  options.classes = {kSportsBall};
  options.score_threshold = 0.5f;
  YoloSegmenter segmenter(options);
  const auto instances = segmenter.Segment(FrameFromImage(image));
  ASSERT_FALSE(instances.empty());
  for (const auto& instance : instances) {
    EXPECT_EQ(instance.class_id, kSportsBall);
    EXPECT_GE(instance.score, 0.5f);
  }
}

TEST(YoloSegmenterTest, BadImagesAndModelsAreRejected) {
  DROPD_REQUIRE_MODEL(model, kYoloSegModel);
  DROPD_REQUIRE_MODEL(fastdepth, kFastDepthModel);
  YoloSegmenter segmenter(OptionsFor(model));
  EXPECT_THROW(segmenter.Segment(FrameFromImage(cv::Mat())), InputError);
  EXPECT_THROW(segmenter.Segment(FrameFromImage(cv::Mat(64, 64, CV_8UC1, cv::Scalar(0)))),
               InputError);
  EXPECT_THROW(YoloSegmenter(OptionsFor(fastdepth)), ModelError);  // a depth net, one output
  EXPECT_THROW(YoloSegmenter(OptionsFor("/nonexistent/yolo.onnx")), ModelError);
  YoloSegmenter::Options wrong_classes = OptionsFor(model);
  wrong_classes.num_classes = 20;  // 116 channels do not split into 4 + 20 + 32
  EXPECT_THROW(YoloSegmenter{wrong_classes}, ModelError);
  YoloSegmenter::Options bad = OptionsFor(model);
  bad.iou_threshold = 0.0f;
  EXPECT_THROW(YoloSegmenter{bad}, ConfigError);
}

}  // namespace
}  // namespace dropd::perception
