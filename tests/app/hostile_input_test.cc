// The CLI against hostile and real-world inputs (issue 12): out-of-range thread and size options,
// devices and folders where files belong, unusable frames, misused output folders, wrong kinds of
// datasets and options past their range. Each must end with exit code 2 and a message naming the
// file, key or flag, never a crash, a hang or a silent exit 0.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <algorithm>
#include <filesystem>
#include <initializer_list>
#include <nlohmann/json.hpp>
#include <opencv2/imgcodecs.hpp>
#include <string>
#include <vector>

#include "app/dropd_cli.h"
#include "common/test_env.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;
using dropd::testing::WriteFile;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kFrames = 12;
constexpr const char* kFastRun = "--depth sensor --keypoints orb --masks none --sequential";

class HostileInputTest : public ::testing::Test {
 protected:
  // One tiny rendered sequence for the whole suite; tests copy it before changing anything.
  static void SetUpTestSuite() {
    const fs::path root = testing::ProcessScratchDir("HostileInputSuite");
    const auto r = testing::RenderTinySequence(root, kFrames);
    ASSERT_EQ(r.exit_code, 0) << r.err;
    sequence_ = new fs::path(root / "seq");
  }
  static void TearDownTestSuite() {
    if (sequence_ != nullptr) fs::remove_all(sequence_->parent_path());
    delete sequence_;
    sequence_ = nullptr;
  }

  void SetUp() override {
    ASSERT_NE(sequence_, nullptr);
    dir_ = dropd::testing::ScratchDir();
  }

  fs::path CopySequence(const std::string& name) const {
    const fs::path copy = dir_ / name;
    fs::copy(*sequence_, copy, fs::copy_options::recursive);
    return copy;
  }

  // `dropd run` on `dataset` with the fast modules and `extra` flags.
  dropd::testing::CliResult Run(const fs::path& dataset, const fs::path& out,
                                const std::string& extra = "") const {
    return RunDropd("run --dataset " + Quote(dataset.string()) + " " + kFastRun + " --out " +
                        Quote(out.string()) + " " + extra,
                    dir_);
  }

  static nlohmann::json Metrics(const fs::path& out) {
    return nlohmann::json::parse(ReadAll(out / "metrics.json"));
  }

  static fs::path* sequence_;
  fs::path dir_;
};

fs::path* HostileInputTest::sequence_ = nullptr;

// Expects exit code 2 with every one of `words` in stderr.
void ExpectBadInput(const dropd::testing::CliResult& r, std::initializer_list<const char*> words) {
  EXPECT_EQ(r.exit_code, 2) << r.out << r.err;
  for (const char* word : words) EXPECT_THAT(r.err, HasSubstr(word));
}

TEST_F(HostileInputTest, ThreadAndSizeOptionsOutOfRangeAreConfigErrors) {
  const struct {
    const char* yaml;
    const char* key;
  } cases[] = {
      {"depth: {backend: {num_threads: 100000}}", "depth.backend.num_threads"},
      {"segmentation: {backend: {num_threads: 100000}}", "segmentation.backend.num_threads"},
      {"frontend: {num_threads: 100000}", "frontend.num_threads"},
      {"frontend: {num_threads: -1}", "frontend.num_threads"},
      {"keypoints: {budget: 100000000}", "keypoints.budget"},
      {"masking: {dilation_radius_px: 1000000}", "masking.dilation_radius_px"},
  };
  for (const auto& c : cases) {
    SCOPED_TRACE(c.yaml);
    const auto config = WriteFile(dir_ / "config.yaml", std::string(c.yaml) + "\n");
    const auto r = RunDropd("run --dataset " + Quote(sequence_->string()) +
                                " --depth sensor --keypoints orb --masks none --config " +
                                Quote(config.string()) + " --out " + Quote((dir_ / "o").string()),
                            dir_);
    ExpectBadInput(r, {c.key, "must be in ["});
    EXPECT_FALSE(fs::exists(dir_ / "o")) << "a failed run left its output folder";
  }
  const auto inspect = RunDropd("inspect --dataset " + Quote(sequence_->string()) +
                                    " --depth sensor --masks none --threads 100000 --out " +
                                    Quote((dir_ / "i").string()),
                                dir_);
  ExpectBadInput(inspect, {"--threads"});
}

TEST_F(HostileInputTest, DevicesFoldersAndHugeFilesAreNotReadAsInput) {
  const fs::path gt = *sequence_ / "groundtruth.txt";
  ExpectBadInput(RunDropd("eval --gt " + Quote(gt.string()) + " --est /dev/zero", dir_),
                 {"/dev/zero", "not a regular file"});
  ExpectBadInput(RunDropd("eval --gt /dev/zero --est " + Quote(gt.string()), dir_),
                 {"/dev/zero", "not a regular file"});
  ExpectBadInput(Run(*sequence_, dir_ / "o1", "--config /dev/zero"),
                 {"/dev/zero", "not a regular file"});
  ExpectBadInput(RunDropd("batch --plan /dev/zero --out " + Quote((dir_ / "b").string()), dir_),
                 {"/dev/zero", "not a regular file"});
  // A folder as --config used to read as an empty file, silently, when --camera was given.
  const fs::path folder = dir_ / "configs";
  fs::create_directories(folder);
  ExpectBadInput(
      Run(*sequence_, dir_ / "o2", "--camera tum_fr1 --config " + Quote(folder.string())),
      {"configs", "is a folder"});
  // Sparse, so the test writes nothing; far above any real config.
  const fs::path huge = dir_ / "huge.yaml";
  WriteFile(huge, "camera: {preset: tum_fr1}\n");
  fs::resize_file(huge, std::uintmax_t{64} << 20);
  ExpectBadInput(Run(*sequence_, dir_ / "o3", "--config " + Quote(huge.string())),
                 {"huge.yaml", "bytes, more than"});
  EXPECT_FALSE(fs::exists(dir_ / "o1") || fs::exists(dir_ / "o2") || fs::exists(dir_ / "o3"));
}

TEST_F(HostileInputTest, ARunThatTrackedNothingFailsAndFewBadFramesAreSkipped) {
  const fs::path broken = CopySequence("broken");
  const fs::path some = CopySequence("some_bad");
  int index = 0;
  for (const auto& entry : fs::directory_iterator(broken / "rgb")) {
    WriteFile(entry.path(), "not an image");
  }
  for (const auto& entry : fs::directory_iterator(some / "rgb")) {
    if (index++ % 5 == 2) WriteFile(entry.path(), "not an image");  // 2 of 12 frames
  }
  const auto none = Run(broken, dir_ / "none");
  ExpectBadInput(none, {"none of its 12 frames could be used", "cannot decode"});
  const auto partly = Run(some, dir_ / "partly");
  ASSERT_EQ(partly.exit_code, 0) << partly.err;
  EXPECT_THAT(partly.out, HasSubstr("skipped 2 unusable frame(s)"));
  const auto metrics = Metrics(dir_ / "partly");
  EXPECT_EQ(metrics["frames"].get<int>(), kFrames);
  EXPECT_EQ(metrics["unusable_frames"].get<int>(), 2);
  EXPECT_EQ(metrics["tracked_frames"].get<int>(), kFrames - 2);
}

TEST_F(HostileInputTest, OutputFolderIsCheckedBeforeTheRunAndNeverMixesRuns) {
  const fs::path file = WriteFile(dir_ / "a_file", "x");
  ExpectBadInput(Run(*sequence_, file), {"--out", "not a folder"});
  ExpectBadInput(Run(*sequence_, file / "sub"), {"--out", "cannot create"});
  ExpectBadInput(Run(*sequence_, "/proc/dropd_out"), {"--out", "/proc/dropd_out"});
  // --save-map is checked before any work, and the --out folder is not created for nothing.
  ExpectBadInput(
      Run(*sequence_, dir_ / "unused", "--save-map " + Quote((file / "m.dmap").string())),
      {"--save-map"});
  ExpectBadInput(Run(*sequence_, dir_ / "unused", "--save-map " + Quote(dir_.string())),
                 {"--save-map", "is a folder"});
  EXPECT_FALSE(fs::exists(dir_ / "unused"));
  // A failing run removes the folder it created.
  ExpectBadInput(Run(dir_ / "no_such_sequence", dir_ / "failed"), {"no_such_sequence"});
  EXPECT_FALSE(fs::exists(dir_ / "failed"));

  const fs::path out = dir_ / "reused";
  ASSERT_EQ(Run(*sequence_, out, "--max-frames 5").exit_code, 0);
  const auto again = Run(*sequence_, out);
  ExpectBadInput(again, {"already holds a run", "--overwrite"});
  EXPECT_EQ(Metrics(out)["frames"].get<int>(), 5) << "the refused run changed the old results";
  const auto replaced = Run(*sequence_, out, "--overwrite");
  ASSERT_EQ(replaced.exit_code, 0) << replaced.err;
  EXPECT_EQ(Metrics(out)["frames"].get<int>(), kFrames);
}

TEST_F(HostileInputTest, WrongDatasetKindsAndWrongSizeFramesAreNamed) {
  const fs::path text = WriteFile(dir_ / "notes.txt", "just some notes\n");
  ExpectBadInput(Run(text, dir_ / "o", "--camera tum_fr1"), {"notes.txt", "not a video file"});
  // A frame of another size, first or later, is skipped with its file named: one rule for all.
  const fs::path sized = CopySequence("sized");
  std::vector<fs::path> images;
  for (const auto& entry : fs::directory_iterator(sized / "rgb")) images.push_back(entry.path());
  std::sort(images.begin(), images.end());
  for (const fs::path& image : {images.front(), images[6]}) {
    ASSERT_TRUE(cv::imwrite(image.string(), cv::Mat(60, 80, CV_8UC3, cv::Scalar(90, 120, 150))));
  }
  const fs::path out = dir_ / "sized_run";
  const auto r = Run(sized, out);
  ASSERT_EQ(r.exit_code, 0) << r.err;
  const auto metrics = Metrics(out);
  EXPECT_EQ(metrics["unusable_frames"].get<int>(), 2);
  EXPECT_THAT(metrics["first_frame_error"].get<std::string>(),
              HasSubstr(images.front().filename().string() + ": image is 80x60"));
}

TEST_F(HostileInputTest, GroundTruthMasksNeedARenderedSequence) {
  const fs::path plain = CopySequence("no_masks");
  ASSERT_TRUE(fs::remove(plain / "mask.txt"));
  const auto r = RunDropd("run --dataset " + Quote(plain.string()) +
                              " --depth sensor --keypoints orb --masks gt --sequential --out " +
                              Quote((dir_ / "o").string()),
                          dir_);
  ExpectBadInput(r, {"segmentation.model", "mask.txt"});
  EXPECT_FALSE(fs::exists(dir_ / "o"));
}

TEST_F(HostileInputTest, OptionsPastTheirRangeAreErrors) {
  const std::string dataset = Quote(sequence_->string());
  ExpectBadInput(
      RunDropd("depth-eval --dataset " + dataset + " --depth sensor --range-mode foo", dir_),
      {"--range-mode"});
  ExpectBadInput(
      RunDropd("depth-eval --dataset " + dataset + " --depth sensor --max-frames -3", dir_),
      {"--max-frames"});
  ExpectBadInput(RunDropd("sim --scenario static_room --size 160x120 --frames 10 --dropout 8:5 "
                          "--out " +
                              Quote((dir_ / "sim").string()),
                          dir_),
                 {"--dropout", "10 frames"});
  const auto inspect =
      RunDropd("inspect --dataset " + dataset + " --frame -1 --depth sensor --masks none --out " +
                   Quote((dir_ / "i").string()),
               dir_);
  ExpectBadInput(inspect, {"--frame"});
  EXPECT_THAT(inspect.out + inspect.err, Not(HasSubstr("18446744073709551615")));
  const fs::path run = dir_ / "empty_run";
  WriteFile(run / "metrics.json", "{}");
  ExpectBadInput(RunDropd("report --run " + Quote(run.string()), dir_),
                 {"metrics.json", "not the metrics.json of a dropd run"});
  EXPECT_FALSE(fs::exists(run / "report.html"));
}

TEST_F(HostileInputTest, BenchFailsWhenThereIsNothingToBenchmark) {
  const fs::path empty = dir_ / "empty_root";
  fs::create_directories(empty);
  ExpectBadInput(RunDropd("bench tum --root " + Quote(empty.string()) + " --out " +
                              Quote((dir_ / "b1").string()),
                          dir_),
                 {"empty_root", "no TUM RGB-D sequence"});
  // Every run fails (all frames unreadable): the benchmark as a whole must fail too.
  const fs::path root = dir_ / "root";
  fs::create_directories(root);
  const fs::path broken = CopySequence("root/broken_seq");
  for (const auto& entry : fs::directory_iterator(broken / "rgb")) {
    WriteFile(entry.path(), "not an image");
  }
  const auto r = RunDropd("bench tum --root " + Quote(root.string()) + " " + kFastRun + " --out " +
                              Quote((dir_ / "b2").string()),
                          dir_);
  EXPECT_EQ(r.exit_code, 1) << r.out << r.err;
  EXPECT_THAT(r.err, HasSubstr("all 1 run(s) failed"));
}

}  // namespace
}  // namespace dropd
