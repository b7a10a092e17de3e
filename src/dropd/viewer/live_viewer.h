#pragma once

// Everything `dropd run --viewer` adds to a run, behind three calls: construct it before any work
// (it binds the port, so a taken port fails fast), Offer() every tracked frame from the tracking
// thread, PublishFinal() after the run (final map) and Linger() once the results are written (keeps
// serving for ViewerOptions::linger_s). Owns the snapshot slot, the snapshot builder and the HTTP
// server.

#include <memory>
#include <string>

#include "dropd/viewer/snapshot_builder.h"
#include "dropd/viewer/snapshot_slot.h"
#include "dropd/viewer/viewer_options.h"
#include "dropd/viewer/viewer_server.h"

namespace dropd::viewer {

class LiveViewer {
 public:
  // Throws what ViewerServer throws (ConfigError naming the key).
  explicit LiveViewer(const ViewerOptions& options);

  void Offer(const frontend::FeatureFrame& frame, const slam::TrackingResult& result,
             const slam::SlamSystem& slam) {
    builder_.Offer(frame, result, slam);
  }

  // The final state (after loop closing and global BA), marked finished on the page.
  void PublishFinal(const slam::SlamSystem& slam) { builder_.PublishFinal(slam); }
  // With linger_s > 0, serves the final state that long before returning.
  void Linger() const;

  std::string url() const { return server_->url(); }
  int port() const { return server_->port(); }

 private:
  ViewerOptions options_;
  SnapshotSlot slot_;
  SnapshotBuilder builder_;
  std::unique_ptr<ViewerServer> server_;
};

}  // namespace dropd::viewer
