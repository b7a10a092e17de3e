#pragma once

// What `dropd run --viewer` serves and how. The viewer is a per-invocation window onto a run, not
// part of what a run computes, so these are command-line flags (docs/viewer.md), not config keys:
// a config file reproduces a result and should not open a port.

#include <string>

namespace dropd::viewer {

struct ViewerOptions {
  // Loopback by default: the page has no authentication, so other machines must be opted in.
  std::string bind_address = "127.0.0.1";
  int port = 8080;  // 0 picks a free port (logged at start)
  // Snapshots per second the tracking thread hands over at most (>= 5 for a live view); frames in
  // between are skipped, so a faster tracker costs no more.
  double publish_hz = 10.0;
  // Map points per update at most: larger maps are subsampled evenly so one update stays small.
  int max_points = 60000;
  int jpeg_quality = 80;  // of the current frame picture, 1-100
  // Seconds to keep serving the final state after the run (0: exit at once).
  double linger_s = 0.0;
  // HTTP worker threads: each open page holds one for its event stream, plus short requests.
  int http_threads = 8;
  // Debian's libjs-three: three.min.js and examples/js/controls/OrbitControls.js are served from
  // here, never from a CDN.
  std::string three_js_dir = "/usr/share/javascript/three";

  // Throws ConfigError naming the key ("viewer.port", ...) of the first bad value.
  void Check() const;
};

}  // namespace dropd::viewer
