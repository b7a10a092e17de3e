// `dropd run --viewer` end to end: a taken port fails the run with exit 2 before any work, the
// viewer flags need --viewer, and a run on a synthetic sequence serves a page that headless
// Chromium loads, fills with map points from the event stream and renders visibly.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <arpa/inet.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <opencv2/core.hpp>
#include <opencv2/imgcodecs.hpp>

#include <chrono>
#include <cstdlib>
#include <filesystem>
#include <regex>
#include <string>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "viewer/child_process.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;
using dropd::testing::Quote;
using dropd::testing::ReadAll;
using dropd::testing::RunDropd;
using ::testing::HasSubstr;

constexpr int kFrames = 40;                             // static_room, 160x120: a few seconds
constexpr auto kStartLimit = std::chrono::seconds(30);  // until the viewer URL is logged
constexpr auto kRunLimit = std::chrono::seconds(60);    // until the run has finished (cold caches)
constexpr int kMinPoints = 100;                         // drawn points that prove the map arrived
constexpr int kShotWidth = 1000;
constexpr int kShotHeight = 600;
constexpr int kSidePanelPx = 340;               // index.html's #side; the 3D view is left of it
constexpr int kMinScenePixels = 400;            // non-background pixels of points and frusta
const cv::Vec3b kBackground(0x18, 0x14, 0x10);  // #101418 in BGR

// A listening socket on a free loopback port, closed at the end of the test.
class TakenPort {
 public:
  TakenPort() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    bind(fd_, reinterpret_cast<sockaddr*>(&a), sizeof(a));
    listen(fd_, 1);
    socklen_t size = sizeof(a);
    getsockname(fd_, reinterpret_cast<sockaddr*>(&a), &size);
    port_ = ntohs(a.sin_port);
  }
  ~TakenPort() { close(fd_); }
  int port() const { return port_; }

 private:
  int fd_ = -1;
  int port_ = 0;
};

std::string RunArgs(const fs::path& dir) {
  return "run --dataset " + Quote((dir / "seq").string()) +
         " --depth sensor --keypoints orb --masks gt --sequential --out " +
         Quote((dir / "run").string());
}

TEST(ViewerCliTest, TakenPortExitsTwoBeforeAnyWork) {
  const fs::path dir = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(dir, 3).exit_code, 0);
  const TakenPort taken;
  const auto r =
      RunDropd(RunArgs(dir) + " --viewer --viewer-port " + std::to_string(taken.port()), dir);
  EXPECT_EQ(r.exit_code, 2) << r.err;
  EXPECT_THAT(r.err, HasSubstr("port " + std::to_string(taken.port())));
  EXPECT_THAT(r.err, HasSubstr("already in use"));
  EXPECT_FALSE(fs::exists(dir / "run")) << "the run started although the port was taken";
}

TEST(ViewerCliTest, ViewerFlagsNeedViewer) {
  const fs::path dir = dropd::testing::ScratchDir();
  const auto r = RunDropd("run --dataset x --viewer-port 9000", dir);
  EXPECT_EQ(r.exit_code, 2);
  EXPECT_THAT(r.out + r.err, HasSubstr("--viewer"));
}

std::optional<std::string> FindChromium() {
  for (const char* path : {"/usr/bin/chromium", "/usr/bin/chromium-browser"}) {
    if (fs::exists(path)) return std::string(path);
  }
  return std::nullopt;
}

// Runs headless Chromium on `url` with `what` (--dump-dom or --screenshot=...); false on failure.
bool Chromium(const std::string& binary, const std::string& url, const std::string& what,
              const fs::path& out, const fs::path& log) {
  const std::string command =
      "timeout 40 " + binary +
      " --headless --no-sandbox --disable-gpu --hide-scrollbars --virtual-time-budget=3000"
      " --window-size=" +
      std::to_string(kShotWidth) + "," + std::to_string(kShotHeight) + " " + what + " " +
      Quote(url) + " > " + Quote(out.string()) + " 2> " + Quote(log.string());
  return std::system(command.c_str()) == 0;
}

int DrawnPoints(const std::string& dom) {
  std::smatch m;
  static const std::regex kDrawn("data-points=\"([0-9]+)\"");
  return std::regex_search(dom, m, kDrawn) ? std::stoi(m[1]) : 0;
}

int SceneInk(const cv::Mat& shot) {
  const cv::Mat scene = shot(cv::Rect(0, 0, shot.cols - kSidePanelPx, shot.rows));
  int ink = 0;
  for (int y = 0; y < scene.rows; ++y) {
    for (int x = 0; x < scene.cols; ++x) {
      const cv::Vec3b p = scene.at<cv::Vec3b>(y, x);
      ink += cv::norm(cv::Vec3i(p) - cv::Vec3i(kBackground)) > 30.0;
    }
  }
  return ink;
}

TEST(ViewerRunTest, HeadlessChromiumShowsTheLiveMap) {
  const auto chromium = FindChromium();
  if (!chromium) {
    const char* message =
        "chromium is not installed (apt-get install chromium): cannot load "
        "the viewer page";
    if (dropd::testing::InCi()) FAIL() << message;
    GTEST_SKIP() << message;
  }
  const fs::path dir = dropd::testing::ScratchDir();
  ASSERT_EQ(dropd::testing::RenderTinySequence(dir, kFrames).exit_code, 0);
  testing::ChildProcess run(
      {"run", "--dataset", (dir / "seq").string(), "--depth", "sensor", "--keypoints", "orb",
       "--masks", "gt", "--sequential", "--out", (dir / "run").string(), "--viewer",
       "--viewer-port", "0", "--viewer-linger-s", "120"},
      dir);
  ASSERT_TRUE(run.started());
  const auto url = run.WaitForLine("viewer: http://", kStartLimit);
  ASSERT_TRUE(url) << "no viewer URL logged: " << run.Stderr();
  const std::string page = "http://" + *url;
  // Once the run is over the page gets the final state and closes its stream, so the network
  // goes idle and Chromium's virtual-time budget can run out: the DOM and screenshot are taken
  // after the page drew what the stream sent. (While a run goes on the stream never ends, and
  // headless Chromium would wait on it.)
  ASSERT_TRUE(run.WaitForLine("viewer: serving the final map", kRunLimit)) << run.Stderr();
  ASSERT_TRUE(Chromium(*chromium, page, "--dump-dom", dir / "dom.html", dir / "chromium.log"))
      << ReadAll(dir / "chromium.log");
  const std::string dom = ReadAll(dir / "dom.html");
  const int drawn = DrawnPoints(dom);
  ASSERT_GE(drawn, kMinPoints) << "the page never showed the map: " << dom << "\n" << run.Stderr();
  EXPECT_THAT(dom, HasSubstr("data:image/jpeg;base64,"));  // the current frame arrived too
  const fs::path shot = dir / "viewer.png";
  ASSERT_TRUE(Chromium(*chromium, page, "--screenshot=" + Quote(shot.string()), dir / "shot.log",
                       dir / "chromium.log"))
      << ReadAll(dir / "chromium.log");
  const cv::Mat image = cv::imread(shot.string(), cv::IMREAD_COLOR);
  ASSERT_FALSE(image.empty()) << ReadAll(dir / "chromium.log");
  ASSERT_EQ(image.cols, kShotWidth);
  ASSERT_EQ(image.rows, kShotHeight);
  EXPECT_GE(SceneInk(image), kMinScenePixels) << "the 3D view looks empty: " << shot;
  run.Kill();
}

}  // namespace
}  // namespace dropd
