#include "dropd/eval/svg_plot.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <fstream>
#include <regex>
#include <sstream>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "eval/synthetic_trajectory.h"
#include "io/io_test_util.h"

namespace dropd::eval {
namespace {

using dropd::testing::FolderEntries;
using dropd::testing::MakeTrajectory;
using ::testing::ElementsAre;
using ::testing::HasSubstr;

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

int Count(const std::string& text, const std::string& needle) {
  int n = 0;
  for (std::size_t pos = text.find(needle); pos != std::string::npos;
       pos = text.find(needle, pos + 1)) {
    ++n;
  }
  return n;
}

io::Trajectory Planar(int n, int flat_axis) {
  io::Trajectory t = MakeTrajectory(n);
  for (auto& pose : t) {
    Vec3d p = pose.T_world_cam.translation();
    p(flat_axis) = 0.001 * p(flat_axis);
    pose.T_world_cam.SetTranslation(p);
  }
  return t;
}

TEST(SvgPlotTest, TopViewUsesTheTwoLargestAxes) {
  EXPECT_EQ(TopViewAxes(Planar(100, 2), {}), std::make_pair(0, 1));
  EXPECT_EQ(TopViewAxes(Planar(100, 1), {}), std::make_pair(0, 2));
  EXPECT_EQ(TopViewAxes({}, Planar(100, 0)), std::make_pair(1, 2));
}

TEST(SvgPlotTest, WritesASelfContainedTwoPanelFigure) {
  const auto dir = dropd::testing::ScratchDir();
  const auto gt = Planar(200, 1);  // flat in y: the top view shows x and z
  const auto est = dropd::testing::AddNoise(gt, 0.01, 0.0, 1);
  std::vector<TimedValue> errors;
  for (std::size_t i = 0; i < gt.size(); ++i) {
    errors.push_back({gt[i].timestamp,
                      (gt[i].T_world_cam.translation() - est[i].T_world_cam.translation()).norm()});
  }
  errors[5].value = std::nan("");  // skipped, not drawn as garbage
  SvgPlotOptions options;
  options.title = "ATE <demo> & more";
  WriteTrajectorySvg(dir / "plot.svg", gt, est, errors, options);
  EXPECT_THAT(FolderEntries(dir), ElementsAre("plot.svg"));
  const std::string svg = ReadAll(dir / "plot.svg");
  EXPECT_EQ(svg.rfind("<?xml", 0), 0u);
  EXPECT_THAT(svg, HasSubstr("<svg xmlns='http://www.w3.org/2000/svg'"));
  EXPECT_THAT(svg, HasSubstr("</svg>"));
  EXPECT_EQ(Count(svg, "<polyline"), 3);  // ground truth, estimate, error curve
  EXPECT_THAT(svg, HasSubstr(">x [m]<"));
  EXPECT_THAT(svg, HasSubstr(">z [m]<"));
  EXPECT_THAT(svg, HasSubstr(">time [s]<"));
  EXPECT_THAT(svg, HasSubstr(">ATE [m]<"));
  EXPECT_THAT(svg, HasSubstr("ATE &lt;demo&gt; &amp; more"));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("nan")));
  EXPECT_THAT(svg, ::testing::Not(HasSubstr("href")));  // nothing external
  // Every polyline point lies inside the figure.
  const std::regex point("([-0-9.]+),([-0-9.]+) ");
  for (auto it = std::sregex_iterator(svg.begin(), svg.end(), point); it != std::sregex_iterator();
       ++it) {
    const double x = std::stod((*it)[1]);
    const double y = std::stod((*it)[2]);
    ASSERT_GE(x, 0.0);
    ASSERT_LE(x, 2.0 * options.panel_width);
    ASSERT_GE(y, 0.0);
    ASSERT_LE(y, options.panel_height + 28.0);
  }
}

TEST(SvgPlotTest, EmptyInputIsAnErrorAndWritesNothing) {
  const auto dir = dropd::testing::ScratchDir();
  EXPECT_THROW(WriteTrajectorySvg(dir / "plot.svg", {}, {}, {}), InputError);
  EXPECT_TRUE(FolderEntries(dir).empty());
  // A static camera (zero extent) still plots.
  io::Trajectory still(5);
  for (int i = 0; i < 5; ++i) still[i].timestamp = i;
  WriteTrajectorySvg(dir / "still.svg", still, still, {{0.0, 0.0}});
  EXPECT_TRUE(std::filesystem::exists(dir / "still.svg"));
}

}  // namespace
}  // namespace dropd::eval
