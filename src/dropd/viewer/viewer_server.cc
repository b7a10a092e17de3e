#include "dropd/viewer/viewer_server.h"

#include <httplib.h>
#include <spdlog/spdlog.h>

#include <atomic>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <thread>

#include "dropd/core/errors.h"
#include "dropd/viewer/bind_probe.h"
#include "dropd/viewer/snapshot_json.h"
#include "dropd/viewer/viewer_assets.h"

namespace dropd::viewer {
namespace {

// An idle stream gets a comment line this often, so proxies and browsers keep it open and a
// closed page is noticed (its write fails) within that time.
constexpr std::chrono::milliseconds kKeepAliveInterval{1000};
// Short keep-alive and I/O timeouts bound how long Stop() waits for idle connections.
constexpr time_t kIdleConnectionSeconds = 1;
constexpr time_t kWriteTimeoutSeconds = 5;
constexpr const char* kThreeJs = "three.min.js";
constexpr const char* kOrbitControls = "examples/js/controls/OrbitControls.js";

std::string ReadFileOrThrow(const std::filesystem::path& path) {
  std::ifstream in(path, std::ios::binary);
  if (!in) {
    throw ConfigError("viewer.three_js_dir",
                      "'" + path.string() +
                          "' not found: the viewer serves Debian's three.js (apt-get install "
                          "libjs-three) or the folder given by viewer.three_js_dir");
  }
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

// One JSON text per snapshot version, made by whichever stream needs it first.
class EventCache {
 public:
  std::shared_ptr<const std::string> Get(const SnapshotSlot::Entry& entry,
                                         const SnapshotJsonOptions& options) {
    std::lock_guard lock(mutex_);
    if (entry.version != version_ || !text_) {
      text_ = std::make_shared<const std::string>(SnapshotToJson(*entry.snapshot, options));
      version_ = entry.version;
    }
    return text_;
  }

 private:
  std::mutex mutex_;
  std::uint64_t version_ = 0;
  std::shared_ptr<const std::string> text_;
};

}  // namespace

struct ViewerServer::Impl {
  ViewerOptions options;
  SnapshotSlot* slot = nullptr;
  SnapshotJsonOptions json;
  EventCache cache;
  std::string three_js;
  std::string orbit_controls;
  httplib::Server server;
  std::thread thread;
  int port = 0;
  bool stopped = false;
  std::atomic<bool> listen_returned{false};

  void AddRoutes();
  void StreamEvents(httplib::Response& response);
  void Bind();
};

void ViewerServer::Impl::AddRoutes() {
  const auto serve = [this](const std::string& path, std::string_view body, const char* type) {
    server.Get(path, [body, type](const httplib::Request&, httplib::Response& res) {
      res.set_content(body.data(), body.size(), type);
    });
  };
  serve("/", Asset("index.html"), "text/html; charset=utf-8");
  serve("/index.html", Asset("index.html"), "text/html; charset=utf-8");
  serve("/viewer.js", Asset("viewer.js"), "text/javascript; charset=utf-8");
  serve("/three/three.min.js", three_js, "text/javascript; charset=utf-8");
  serve("/three/OrbitControls.js", orbit_controls, "text/javascript; charset=utf-8");
  server.Get("/snapshot.json", [this](const httplib::Request&, httplib::Response& res) {
    const SnapshotSlot::Entry entry = slot->Latest();
    if (!entry.snapshot) {
      res.status = 503;
      res.set_content("no frame tracked yet", "text/plain");
      return;
    }
    res.set_content(*cache.Get(entry, json), "application/json");
  });
  server.Get("/events",
             [this](const httplib::Request&, httplib::Response& res) { StreamEvents(res); });
}

// Each call of the provider blocks on the slot until there is something to send (a new snapshot,
// or a keep-alive comment after kKeepAliveInterval); returning false ends the stream.
void ViewerServer::Impl::StreamEvents(httplib::Response& res) {
  res.set_header("Cache-Control", "no-cache");
  res.set_header("X-Accel-Buffering", "no");
  std::uint64_t seen = 0;
  bool started = false;
  res.set_chunked_content_provider(
      "text/event-stream", [this, seen, started](std::size_t, httplib::DataSink& sink) mutable {
        if (!started) {
          started = true;  // reconnect after a second if the stream breaks
          static constexpr char kRetry[] = "retry: 1000\n\n";
          if (!sink.write(kRetry, sizeof(kRetry) - 1)) return false;
        }
        const SnapshotSlot::Entry entry = slot->WaitNewer(seen, kKeepAliveInterval);
        if (slot->closed()) return false;
        if (entry.version == seen || !entry.snapshot) {
          static constexpr char kComment[] = ": keep-alive\n\n";
          return sink.write(kComment, sizeof(kComment) - 1);
        }
        seen = entry.version;
        const auto text = cache.Get(entry, json);
        std::string event = "event: snapshot\ndata: ";
        event.reserve(event.size() + text->size() + 2);
        event += *text;  // JSON without raw newlines: one data line
        event += "\n\n";
        return sink.write(event.data(), event.size());
      });
}

void ViewerServer::Impl::Bind() {
  if (options.port == 0) {
    port = server.bind_to_any_port(options.bind_address);
  } else {
    port = server.bind_to_port(options.bind_address, options.port) ? options.port : -1;
  }
  if (port > 0) return;
  std::string reason = BindFailureReason(options.bind_address, options.port);
  if (reason.empty()) {
    reason = "cannot listen on " + options.bind_address + ":" + std::to_string(options.port);
  }
  const bool address_problem = reason.find("port ") != 0;
  throw ConfigError(address_problem ? "viewer.bind" : "viewer.port", reason);
}

ViewerServer::ViewerServer(const ViewerOptions& options, SnapshotSlot* slot)
    : impl_(std::make_unique<Impl>()) {
  options.Check();
  Impl& s = *impl_;
  s.options = options;
  s.slot = slot;
  s.json.max_points = options.max_points;
  s.json.jpeg_quality = options.jpeg_quality;
  const std::filesystem::path three(options.three_js_dir);
  s.three_js = ReadFileOrThrow(three / kThreeJs);
  s.orbit_controls = ReadFileOrThrow(three / kOrbitControls);
  const int threads = options.http_threads;
  s.server.new_task_queue = [threads] { return new httplib::ThreadPool(threads); };
  s.server.set_keep_alive_timeout(kIdleConnectionSeconds);
  s.server.set_read_timeout(kIdleConnectionSeconds, 0);
  s.server.set_write_timeout(kWriteTimeoutSeconds, 0);
  s.AddRoutes();
  s.Bind();
  s.thread = std::thread([&s] {
    s.server.listen_after_bind();
    s.listen_returned = true;
  });
  // httplib's stop() is a no-op until the listener runs, so a Stop() right after construction
  // could otherwise leave the thread listening for ever. This waits microseconds, once.
  while (!s.server.is_running() && !s.listen_returned) std::this_thread::yield();
  if (options.bind_address != "127.0.0.1" && options.bind_address != "localhost" &&
      options.bind_address != "::1") {
    spdlog::warn("viewer: listening on {} - reachable from other machines, without a password",
                 options.bind_address);
  }
  spdlog::info("viewer: {}", url());
}

ViewerServer::~ViewerServer() { Stop(); }

int ViewerServer::port() const { return impl_->port; }

std::string ViewerServer::url() const {
  const std::string& host = impl_->options.bind_address;
  const bool ipv6 = host.find(':') != std::string::npos;
  return "http://" + (ipv6 ? "[" + host + "]" : host) + ":" + std::to_string(impl_->port) + "/";
}

void ViewerServer::Stop() {
  if (impl_->stopped) return;
  impl_->stopped = true;
  impl_->slot->Close();  // event streams return from their wait and end
  impl_->server.stop();
  if (impl_->thread.joinable()) impl_->thread.join();
}

bool ViewerAvailable() { return true; }

}  // namespace dropd::viewer
