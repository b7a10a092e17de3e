#include "dropd/app/viewer_flags.h"

#include <csignal>

namespace dropd::app {

void AddViewerFlags(CLI::App* cmd, ViewerFlags* f) {
  CLI::Option* viewer = cmd->add_flag(
      "--viewer", f->enabled, "Serve a live 3D view of the run in the browser (docs/viewer.md)");
  cmd->add_option("--viewer-port", f->options.port, "Viewer port (0: any free port, logged)")
      ->capture_default_str()
      ->needs(viewer);
  cmd->add_option("--viewer-bind", f->options.bind_address,
                  "Viewer address; other than 127.0.0.1 makes it reachable from other machines")
      ->capture_default_str()
      ->needs(viewer);
  cmd->add_option("--viewer-linger-s", f->options.linger_s,
                  "Keep serving the final map this many seconds after the run")
      ->capture_default_str()
      ->needs(viewer);
  cmd->add_option("--viewer-hz", f->options.publish_hz, "Viewer updates per second at most")
      ->capture_default_str()
      ->needs(viewer);
}

std::unique_ptr<viewer::LiveViewer> StartViewer(const ViewerFlags& flags) {
  if (!flags.enabled) return nullptr;
  return std::make_unique<viewer::LiveViewer>(flags.options);
}

void LingerWithDefaultSignals(const viewer::LiveViewer& viewer) {
  std::signal(SIGINT, SIG_DFL);
  std::signal(SIGTERM, SIG_DFL);
  viewer.Linger();
}

}  // namespace dropd::app
