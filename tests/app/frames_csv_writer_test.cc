// frames.csv is streamed row by row (FramesCsvWriter): the bytes must be those the one-pass writer
// wrote before (a golden row and header), every row must be on disk as soon as it was appended,
// and a module that first appears late must give the file every later writer would have written.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <filesystem>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/frames_csv_writer.h"
#include "dropd/app/report_inputs.h"
#include "dropd/core/errors.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::ReadAll;

app::FrameLog SampleFrame() {
  app::FrameLog f;
  f.index = 7;
  f.timestamp = 1305031102.175304;
  f.state = "ok";
  f.method = "motion_model";
  f.keypoints = 812;
  f.removed_dynamic = 31;
  f.without_depth = 4;
  f.matches = 420;
  f.inliers = 388;
  f.keyframe = true;
  f.depth_scale = 1.0234567;
  f.depth_sigma_factor = 0.5;
  f.dropped_geometry = 3;
  f.culled_dynamic_points = 2;
  f.kept_static_instance = 17;
  f.culled_instance_points = 5;
  f.timings_ms = {{"depth", 61.23456}, {"keypoints", 9.8764}, {"tracking", 12.0}};
  return f;
}

TEST(FramesCsvWriterTest, RowAndHeaderAreTheFormatOfBefore) {
  const app::FrameLog f = SampleFrame();
  const std::vector<std::string> keys = {"depth", "keypoints", "segmentation", "tracking"};
  EXPECT_EQ(app::FramesCsvWriter::Header(keys),
            "index,timestamp,state,method,keypoints,removed_dynamic,without_depth,matches,"
            "inliers,keyframe,depth_scale,depth_sigma_factor,dropped_geometry,"
            "culled_dynamic_points,kept_static_instance,culled_instance_points,depth_ms,"
            "keypoints_ms,segmentation_ms,tracking_ms\n");
  // A module the frame did not run is 0.000, as before.
  EXPECT_EQ(app::FramesCsvWriter::Row(f, keys),
            "7,1305031102.175304,ok,motion_model,812,31,4,420,388,1,1.023457,0.500000,3,2,17,5,"
            "61.235,9.876,0.000,12.000\n");
}

TEST(FramesCsvWriterTest, EveryRowIsOnDiskOnceAppended) {
  const fs::path path = dropd::testing::ScratchDir() / "frames.csv";
  app::FramesCsvWriter writer(path);
  EXPECT_FALSE(fs::exists(path));  // nothing before the first frame
  app::FrameLog f = SampleFrame();
  const std::vector<std::string> keys = {"depth", "keypoints", "tracking"};
  std::string expected = app::FramesCsvWriter::Header(keys);
  for (int i = 0; i < 3; ++i) {
    f.index = static_cast<std::size_t>(i);
    writer.Append(f);
    expected += app::FramesCsvWriter::Row(f, keys);
    EXPECT_EQ(ReadAll(path), expected) << "after frame " << i;  // flushed, not at Finish()
  }
  writer.Finish();
  EXPECT_EQ(ReadAll(path), expected);
  EXPECT_EQ(writer.rows(), 3u);
  EXPECT_EQ(app::ParseFramesCsv(ReadAll(path), path.string()).size(), 3u);
}

TEST(FramesCsvWriterTest, LateModuleGivesTheFileOfAOnePassWriter) {
  const fs::path path = dropd::testing::ScratchDir() / "frames.csv";
  app::FrameLog unusable;  // an unreadable first frame: no front-end timings
  unusable.state = "not_initialized";
  unusable.error = "cannot read";
  unusable.timings_ms = {{"tracking", 0.25}};
  app::FrameLog second = SampleFrame();
  second.index = 1;
  app::FrameLog third = SampleFrame();
  third.index = 2;
  third.timings_ms["segmentation"] = 40.5;  // yet another module
  app::FramesCsvWriter writer(path);
  for (const app::FrameLog* f : {&unusable, &second, &third}) writer.Append(*f);
  writer.Finish();
  const std::vector<std::string> all = {"depth", "keypoints", "segmentation", "tracking"};
  EXPECT_EQ(ReadAll(path),
            app::FramesCsvWriter::Header(all) + app::FramesCsvWriter::Row(unusable, all) +
                app::FramesCsvWriter::Row(second, all) + app::FramesCsvWriter::Row(third, all));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
}

TEST(FramesCsvWriterTest, NoFramesGiveTheHeaderOnly) {
  const fs::path path = dropd::testing::ScratchDir() / "frames.csv";
  app::FramesCsvWriter writer(path);
  writer.Finish();
  EXPECT_EQ(ReadAll(path), app::FramesCsvWriter::Header({}));
  EXPECT_TRUE(app::ParseFramesCsv(ReadAll(path), path.string()).empty());
}

TEST(FramesCsvWriterTest, UnwritableFileIsNamed) {
  const fs::path dir = dropd::testing::ScratchDir() / "frames.csv";  // a folder of that name
  fs::create_directories(dir);
  app::FramesCsvWriter writer(dir);
  EXPECT_THAT([&] { writer.Append(SampleFrame()); },
              ::testing::ThrowsMessage<InputError>(::testing::HasSubstr(dir.string())));
}

}  // namespace
}  // namespace dropd
