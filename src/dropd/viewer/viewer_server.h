#pragma once

// The viewer's HTTP server: serves the page (viewer_assets.h), Debian's three.js, the latest
// snapshot as JSON, and a Server-Sent Events stream that pushes every new snapshot to each open
// page. Its threads wait on the SnapshotSlot's condition variable and do all serialisation (one
// JSON text per snapshot, shared by the streams), so tracking only ever publishes a pointer.
// Binding happens in the constructor, so a taken port fails the run before any work starts.

#include <memory>
#include <string>

#include "dropd/viewer/snapshot_slot.h"
#include "dropd/viewer/viewer_options.h"

namespace dropd::viewer {

class ViewerServer {
 public:
  // Throws ConfigError naming viewer.port / viewer.bind when the socket cannot be bound (the
  // message names the port and why), viewer.three_js_dir when three.js is missing, or
  // viewer.enabled when dropd was built without cpp-httplib.
  ViewerServer(const ViewerOptions& options, SnapshotSlot* slot);
  ~ViewerServer();
  ViewerServer(const ViewerServer&) = delete;
  ViewerServer& operator=(const ViewerServer&) = delete;

  int port() const;         // the bound port (the chosen one when options.port was 0)
  std::string url() const;  // http://ADDRESS:PORT/

  // Closes the event streams and stops serving; idempotent (also done by the destructor).
  void Stop();

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

// False when dropd was built without cpp-httplib (libcpp-httplib-dev).
bool ViewerAvailable();

}  // namespace dropd::viewer
