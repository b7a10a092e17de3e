// Tests of the HTML run report and `dropd demo`: known answers for the small building blocks
// (base64, escaping, frames.csv), then a short synthetic run whose report must be self-contained,
// hold every section and the embedded frames, and render in headless Chromium to a page that is
// visibly not blank; `dropd report` must rebuild it from the run folder; `dropd demo --quick` must
// run end to end and print its headline numbers.

#include <gmock/gmock.h>
#include <gtest/gtest.h>
#include <sys/wait.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cstdlib>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/app/report_svg.h"
#include "dropd/app/report_writer.h"
#include "dropd/app/run_job.h"
#include "dropd/core/errors.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/sequence_generator.h"

namespace dropd {
namespace {

using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;
using ::testing::HasSubstr;
using ::testing::Not;

constexpr int kRunFrames = 36;    // short, but enough to initialise and add keyframes
constexpr int kReportFrames = 3;  // pictures the report embeds
constexpr int kShotWidth = 1200;  // px, Chromium window
constexpr int kShotHeight = 2000;
// A rendered report has text, tables and charts on white: a blank or failed page is one colour.
constexpr double kMinGrayStddev = 20.0;
constexpr double kMinInkFraction = 0.04;  // pixels darker than kInkLevel
constexpr int kInkLevel = 235;

// Counts non-overlapping occurrences.
int Count(const std::string& text, const std::string& what) {
  int n = 0;
  for (std::size_t p = text.find(what); p != std::string::npos;
       p = text.find(what, p + what.size()))
    ++n;
  return n;
}

void ExpectSelfContained(const std::string& html) {
  EXPECT_THAT(html, Not(HasSubstr("http://")));
  EXPECT_THAT(html, Not(HasSubstr("https://")));
  EXPECT_THAT(html, Not(HasSubstr("<script")));
  EXPECT_THAT(html, Not(HasSubstr("<link")));
  EXPECT_THAT(html, Not(HasSubstr("url(")));
}

std::optional<std::string> FindChromium() {
  for (const char* name : {"chromium", "chromium-browser", "google-chrome"}) {
    const std::string probe = std::string("command -v ") + name + " > /dev/null 2>&1";
    if (std::system(probe.c_str()) == 0) return std::string(name);
  }
  return std::nullopt;
}

TEST(ReportPartsTest, EscapesMarkup) {
  EXPECT_EQ(app::HtmlEscape("a<b>&\"c\""), "a&lt;b&gt;&amp;&quot;c&quot;");
}

TEST(ReportPartsTest, ChartsWithoutDataSaySo) {
  app::SvgChartOptions options;
  EXPECT_THAT(app::LineChartSvg({}, options), HasSubstr("no data"));
  EXPECT_THAT(app::BarChartSvg({}, {"median"}, {"#000000"}, options), HasSubstr("no data"));
  app::SvgSeries line{"est", "#123456", {0.0, 1.0, 2.0}, {1.0, 3.0, 2.0}, false};
  const std::string svg = app::LineChartSvg({line}, options);
  EXPECT_THAT(svg, HasSubstr("<polyline"));
  EXPECT_THAT(svg, HasSubstr("#123456"));
  EXPECT_THAT(svg, Not(HasSubstr("no data")));
}

TEST(ReportPartsTest, ParsesFramesCsvAndNamesBadLines) {
  const std::string header =
      "index,timestamp,state,method,keypoints,removed_dynamic,without_depth,matches,inliers,"
      "keyframe,depth_scale,total_ms\n";
  const auto rows =
      app::ParseFramesCsv(header +
                              "0,1.000000,not_initialized,,500,10,3,0,0,1,1.0,30.0\n"
                              "1,1.033333,ok,motion_model,480,12,2,300,250,0,1.0,28.0\n",
                          "frames.csv");
  ASSERT_EQ(rows.size(), 2u);
  EXPECT_EQ(rows[1].index, 1u);
  EXPECT_DOUBLE_EQ(rows[1].timestamp, 1.033333);
  EXPECT_EQ(rows[1].state, "ok");
  EXPECT_EQ(rows[1].inliers, 250);
  EXPECT_TRUE(rows[0].keyframe);
  EXPECT_EQ(rows[0].removed_dynamic, 10);
  try {
    app::ParseFramesCsv(header + "0,1.0,ok\n", "frames.csv");
    FAIL() << "a short row must be refused";
  } catch (const InputError& e) {
    EXPECT_THAT(e.what(), HasSubstr("frames.csv:2"));
  }
}

class ReportRunTest : public ::testing::Test {
 protected:
  static void SetUpTestSuite() {
    // ScratchDir() names folders after the running test, and none runs yet here. ctest runs
    // each test in its own process, in parallel: the process id keeps their folders apart.
    dir_ = new std::filesystem::path(std::filesystem::path(DROPD_BINARY_DIR) / "test_scratch" /
                                     ("ReportRunTest." + std::to_string(::getpid())));
    std::filesystem::remove_all(*dir_);
    std::filesystem::create_directories(*dir_);
    sim::ScenarioOptions scenario_options;
    scenario_options.name = "walking_people";
    scenario_options.frames = kRunFrames;
    scenario_options.width = 320;  // the simulator scales its camera with the width
    scenario_options.height = 240;
    sim::Scenario scenario = sim::MakeScenario(scenario_options);
    sim::GenerateSequence(&scenario, *dir_ / "sequence", false);

    RunConfig config = LoadRunConfig("");
    config.dataset = (*dir_ / "sequence").string();
    config.depth.model = "simulated:dav2";
    config.segmentation.model = "gt";
    config.keypoints.detector = "orb";
    config.keypoints.budget = 600;
    config.slam.threaded = false;  // sequential: deterministic
    config.frontend.num_threads = 0;
    config.pipelined = false;
    app::RunJobOptions options;
    options.out_dir = *dir_ / "run";
    options.report = true;
    options.handle_interrupt = false;
    options.report_frames.count = kReportFrames;
    job_ = new app::RunJobResult(app::RunToFolder(config, options));
  }
  static void TearDownTestSuite() {
    delete job_;
    std::filesystem::remove_all(*dir_);  // per-process folder: would pile up otherwise
    delete dir_;
  }
  static std::filesystem::path* dir_;
  static app::RunJobResult* job_;
};

std::filesystem::path* ReportRunTest::dir_ = nullptr;
app::RunJobResult* ReportRunTest::job_ = nullptr;

TEST_F(ReportRunTest, ReportIsSelfContainedAndComplete) {
  ASSERT_TRUE(job_->report.has_value());
  EXPECT_EQ(*job_->report, *dir_ / "run" / "report.html");
  const std::string html = ReadAll(*job_->report);
  ExpectSelfContained(html);
  for (const char* section :
       {"Headline metrics", "Trajectory", "ATE over time", "Tracking over time",
        "Per-module timing", "Frames", "Configuration"}) {
    EXPECT_THAT(html, HasSubstr(section));
  }
  EXPECT_EQ(Count(html, "src=\"data:image/jpeg;base64,"), kReportFrames);
  EXPECT_GE(Count(html, "<svg"), 5);  // two trajectory views, ATE, state strip, counts, timing
  EXPECT_THAT(html, HasSubstr("top view (x-y)"));
  EXPECT_THAT(html, HasSubstr("side view (x-z)"));
  EXPECT_THAT(html, HasSubstr("simulated:dav2"));  // the config and the depth source
  // The headline ATE the report shows is the one metrics.json holds.
  ASSERT_TRUE(job_->metrics.contains("ate_se3"));
  char ate[64];
  std::snprintf(ate, sizeof(ate), "%.2f cm RMSE",
                100.0 * job_->metrics["ate_se3"]["rmse"].get<double>());
  EXPECT_THAT(html, HasSubstr(ate));
}

TEST_F(ReportRunTest, ReportCommandRebuildsWithoutFrames) {
  const auto run = *dir_ / "run";
  const auto copy = *dir_ / "rebuilt";
  std::filesystem::create_directories(copy);
  for (const char* file : {"metrics.json", "CameraTrajectory.txt", "frames.csv"}) {
    std::filesystem::copy_file(run / file, copy / file,
                               std::filesystem::copy_options::overwrite_existing);
  }
  const auto result = RunDropd("report --run " + Quote(copy.string()), *dir_);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("report.html"));
  const std::string html = ReadAll(copy / "report.html");
  ExpectSelfContained(html);
  EXPECT_THAT(html, HasSubstr("ATE over time"));  // ground truth found through the dataset
  EXPECT_EQ(Count(html, "data:image/jpeg"), 0);
  EXPECT_THAT(html, HasSubstr("No frame pictures"));

  const auto missing = RunDropd("report --run " + Quote((*dir_ / "absent").string()), *dir_);
  EXPECT_EQ(missing.exit_code, 2);
  EXPECT_THAT(missing.err, HasSubstr("absent"));
}

TEST_F(ReportRunTest, RendersInHeadlessChromium) {
  const auto chromium = FindChromium();
  if (!chromium) {
    const char* message =
        "chromium is not installed (apt-get install chromium): cannot render the report";
    if (dropd::testing::InCi()) FAIL() << message;
    GTEST_SKIP() << message;
  }
  const auto shot = *dir_ / "report.png";
  std::filesystem::remove(shot);
  const std::string command =
      "timeout 120 " + *chromium +
      " --headless --no-sandbox --disable-gpu --hide-scrollbars "
      "--screenshot=" +
      Quote(shot.string()) + " --window-size=" + std::to_string(kShotWidth) + "," +
      std::to_string(kShotHeight) + " " + Quote("file://" + job_->report->string()) + " > " +
      Quote((*dir_ / "chromium.log").string()) + " 2>&1";
  ASSERT_EQ(std::system(command.c_str()), 0) << ReadAll(*dir_ / "chromium.log");
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_GRAYSCALE);
  ASSERT_FALSE(image.empty()) << "no screenshot: " << ReadAll(*dir_ / "chromium.log");
  EXPECT_EQ(image.cols, kShotWidth);
  EXPECT_EQ(image.rows, kShotHeight);
  cv::Scalar mean, stddev;
  cv::meanStdDev(image, mean, stddev);
  EXPECT_GT(stddev[0], kMinGrayStddev);
  const double ink = static_cast<double>(cv::countNonZero(image < kInkLevel)) / image.total();
  EXPECT_GT(ink, kMinInkFraction);
}

TEST(DemoCommandTest, QuickDemoRunsEndToEnd) {
  const auto dir = dropd::testing::ScratchDir();
  const auto out = dir / "demo";
  const auto result = RunDropd("demo --quick --frames 30 --out " + Quote(out.string()), dir);
  ASSERT_EQ(result.exit_code, 0) << result.err;
  EXPECT_THAT(result.out, HasSubstr("synthetic walking_people (30 frames"));
  EXPECT_THAT(result.out, HasSubstr("ATE RMSE se3"));
  EXPECT_THAT(result.out, HasSubstr("tracked"));
  EXPECT_THAT(result.out, HasSubstr("FPS"));
  EXPECT_TRUE(std::filesystem::exists(out / "sequence" / "groundtruth.txt"));
  const auto metrics = nlohmann::json::parse(ReadAll(out / "synthetic" / "metrics.json"));
  EXPECT_EQ(metrics["frames"].get<int>(), 30);
  ExpectSelfContained(ReadAll(out / "synthetic" / "report.html"));
  if (std::filesystem::exists(out / "tum_fr1_xyz")) {
    EXPECT_THAT(result.out, HasSubstr("real TUM fr1/xyz clip"));
    ExpectSelfContained(ReadAll(out / "tum_fr1_xyz" / "report.html"));
  } else {
    EXPECT_THAT(result.out, HasSubstr("real networks: skipped"));
    EXPECT_FALSE(dropd::testing::InCi()) << "CI provides the models and the clip";
  }
}

}  // namespace
}  // namespace dropd
