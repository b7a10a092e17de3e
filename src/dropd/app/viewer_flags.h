#pragma once

// The `dropd run` flags of the live viewer (--viewer, --viewer-port, --viewer-bind,
// --viewer-linger-s, --viewer-hz; docs/viewer.md) and the viewer they start.

#include <CLI/CLI.hpp>

#include <memory>

#include "dropd/viewer/live_viewer.h"
#include "dropd/viewer/viewer_options.h"

namespace dropd::app {

struct ViewerFlags {
  bool enabled = false;  // --viewer
  viewer::ViewerOptions options;
};

void AddViewerFlags(CLI::App* cmd, ViewerFlags* flags);

// The started viewer (port bound, serving) when --viewer was given, else null. Throws
// ConfigError (exit 2) when the port is taken or dropd was built without the viewer.
std::unique_ptr<viewer::LiveViewer> StartViewer(const ViewerFlags& flags);

// Ctrl-C during the linger ends the process at once: the results are already written, and the
// run's own handler would only ask a finished run to stop.
void LingerWithDefaultSignals(const viewer::LiveViewer& viewer);

}  // namespace dropd::app
