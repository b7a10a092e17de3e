// The viewer's HTTP server through cpp-httplib's client: the page, Debian's three.js and the
// latest snapshot are served; the event stream pushes each new snapshot in order and ends when
// the server stops; a taken port, a foreign address and a missing three.js are ConfigErrors that
// say which. Servers bind port 0 (a free one), so tests never collide.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/viewer/viewer_server.h"

#ifdef DROPD_HAVE_VIEWER
#include <arpa/inet.h>
#include <httplib.h>
#include <netinet/in.h>
#include <sys/socket.h>
#include <unistd.h>

#include <chrono>
#include <filesystem>
#include <future>
#include <nlohmann/json.hpp>
#include <vector>
#endif

namespace dropd::viewer {
namespace {

using ::testing::HasSubstr;
using ::testing::Not;

#ifdef DROPD_HAVE_VIEWER

constexpr time_t kClientTimeoutSeconds = 10;  // a hung server fails the test instead of hanging it
constexpr int kStreamedFrames = 5;

// Debian's libjs-three; without it the server refuses to start (tested below).
bool HaveThreeJs() {
  return std::filesystem::exists(ViewerOptions{}.three_js_dir + "/three.min.js");
}

#define REQUIRE_THREE_JS()                                                           \
  if (!HaveThreeJs()) {                                                              \
    const char* message = "three.js is not installed (apt-get install libjs-three)"; \
    if (::dropd::testing::InCi()) FAIL() << message;                                 \
    GTEST_SKIP() << message;                                                         \
  }

ViewerOptions AnyPort() {
  ViewerOptions o;
  o.port = 0;
  return o;
}

httplib::Client ClientOf(const ViewerServer& server) {
  httplib::Client client("127.0.0.1", server.port());
  client.set_read_timeout(kClientTimeoutSeconds, 0);
  client.set_connection_timeout(kClientTimeoutSeconds, 0);
  return client;
}

std::shared_ptr<const Snapshot> Frame(std::size_t index) {
  auto s = std::make_shared<Snapshot>();
  s->frame_index = index;
  s->state = "ok";
  s->map_points = {{Eigen::Vector3f(1, 2, 3), cv::Vec3b(0, 0, 255)}};
  s->total_map_points = 1;
  return s;
}

// A listening socket on a free loopback port, closed at the end of the test.
class TakenPort {
 public:
  TakenPort() {
    fd_ = socket(AF_INET, SOCK_STREAM, 0);
    sockaddr_in a{};
    a.sin_family = AF_INET;
    a.sin_addr.s_addr = htonl(INADDR_LOOPBACK);
    a.sin_port = 0;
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

TEST(ViewerServerTest, ServesPageThreeJsAndLatestSnapshot) {
  REQUIRE_THREE_JS();
  SnapshotSlot slot;
  ViewerServer server(AnyPort(), &slot);
  ASSERT_GT(server.port(), 0);
  EXPECT_EQ(server.url(), "http://127.0.0.1:" + std::to_string(server.port()) + "/");
  httplib::Client client = ClientOf(server);
  const auto page = client.Get("/");
  ASSERT_TRUE(page) << httplib::to_string(page.error());
  EXPECT_EQ(page->status, 200);
  EXPECT_THAT(page->body, HasSubstr("<script src=\"/three/three.min.js\">"));
  EXPECT_THAT(page->body, Not(HasSubstr("http://")));  // nothing from elsewhere
  const auto script = client.Get("/viewer.js");
  ASSERT_TRUE(script);
  EXPECT_THAT(script->body, HasSubstr("new EventSource('/events')"));
  const auto three = client.Get("/three/three.min.js");
  ASSERT_TRUE(three);
  EXPECT_EQ(three->status, 200);
  EXPECT_THAT(three->body, HasSubstr("REVISION"));
  const auto controls = client.Get("/three/OrbitControls.js");
  ASSERT_TRUE(controls);
  EXPECT_THAT(controls->body, HasSubstr("OrbitControls"));
  const auto none_yet = client.Get("/snapshot.json");
  ASSERT_TRUE(none_yet);
  EXPECT_EQ(none_yet->status, 503);
  slot.Publish(Frame(3));
  const auto latest = client.Get("/snapshot.json");
  ASSERT_TRUE(latest);
  EXPECT_EQ(latest->status, 200);
  EXPECT_EQ(nlohmann::json::parse(latest->body)["frame"], 3);
  EXPECT_EQ(client.Get("/absent")->status, 404);
}

// Reads the event stream; each event received publishes the next frame, so the stream must
// deliver every one, in order, as it is published.
TEST(ViewerServerTest, EventStreamPushesEachNewSnapshot) {
  REQUIRE_THREE_JS();
  SnapshotSlot slot;
  ViewerServer server(AnyPort(), &slot);
  slot.Publish(Frame(1));
  httplib::Client client = ClientOf(server);
  std::string buffer;
  std::vector<int> frames;
  std::string content_type;
  const auto result = client.Get(
      "/events",
      [&](const httplib::Response& r) {
        content_type = r.get_header_value("Content-Type");
        return true;
      },
      [&](const char* data, std::size_t size) {
        buffer.append(data, size);
        for (std::size_t end; (end = buffer.find("\n\n")) != std::string::npos;) {
          const std::string event = buffer.substr(0, end);
          buffer.erase(0, end + 2);
          const std::size_t at = event.find("data: ");
          if (event.rfind("event: snapshot", 0) != 0 || at == std::string::npos) continue;
          frames.push_back(nlohmann::json::parse(event.substr(at + 6))["frame"]);
          if (static_cast<int>(frames.size()) == kStreamedFrames) return false;  // done
          slot.Publish(Frame(frames.back() + 1));
        }
        return true;
      });
  EXPECT_EQ(content_type, "text/event-stream");
  EXPECT_EQ(frames, (std::vector<int>{1, 2, 3, 4, 5}));
}

TEST(ViewerServerTest, StopEndsOpenEventStreams) {
  REQUIRE_THREE_JS();
  SnapshotSlot slot;
  auto server = std::make_unique<ViewerServer>(AnyPort(), &slot);
  std::promise<void> connected;
  auto reader = std::async(std::launch::async, [&] {
    httplib::Client client = ClientOf(*server);
    bool first = true;
    client.Get("/events", [&](const char*, std::size_t) {
      if (first) connected.set_value();
      first = false;
      return true;
    });
  });
  ASSERT_EQ(connected.get_future().wait_for(std::chrono::seconds(kClientTimeoutSeconds)),
            std::future_status::ready);
  const auto start = std::chrono::steady_clock::now();
  server->Stop();
  EXPECT_EQ(reader.wait_for(std::chrono::seconds(kClientTimeoutSeconds)),
            std::future_status::ready);
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}

TEST(ViewerServerTest, TakenPortIsAConfigErrorNamingIt) {
  REQUIRE_THREE_JS();
  const TakenPort taken;
  SnapshotSlot slot;
  ViewerOptions options;
  options.port = taken.port();
  try {
    ViewerServer server(options, &slot);
    FAIL() << "port " << taken.port() << " is taken, the server must not start";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "viewer.port");
    EXPECT_THAT(e.what(), HasSubstr("port " + std::to_string(taken.port())));
    EXPECT_THAT(e.what(), HasSubstr("already in use"));
  }
}

TEST(ViewerServerTest, ForeignAddressAndMissingThreeJsAreConfigErrors) {
  REQUIRE_THREE_JS();
  SnapshotSlot slot;
  ViewerOptions foreign = AnyPort();
  foreign.bind_address = "192.0.2.1";  // TEST-NET-1: never an address of this machine
  try {
    ViewerServer server(foreign, &slot);
    FAIL() << "192.0.2.1 is not local";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "viewer.bind");
    EXPECT_THAT(e.what(), HasSubstr("192.0.2.1"));
  }
  ViewerOptions no_three = AnyPort();
  no_three.three_js_dir = "/nonexistent/three";
  try {
    ViewerServer server(no_three, &slot);
    FAIL() << "three.js is missing";
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), "viewer.three_js_dir");
    EXPECT_THAT(e.what(), HasSubstr("libjs-three"));
  }
}

#else  // built without cpp-httplib

TEST(ViewerServerTest, UnavailableWithoutHttplib) {
  SnapshotSlot slot;
  EXPECT_FALSE(ViewerAvailable());
  try {
    ViewerServer server(ViewerOptions{}, &slot);
    FAIL() << "no server without cpp-httplib";
  } catch (const ConfigError& e) {
    EXPECT_THAT(e.what(), HasSubstr("libcpp-httplib-dev"));
  }
  const char* message = "built without cpp-httplib (apt-get install libcpp-httplib-dev)";
  if (::dropd::testing::InCi()) FAIL() << message;
  GTEST_SKIP() << message;
}

#endif

}  // namespace
}  // namespace dropd::viewer
