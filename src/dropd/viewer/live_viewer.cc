#include "dropd/viewer/live_viewer.h"

#include <spdlog/spdlog.h>

#include <chrono>
#include <thread>

namespace dropd::viewer {

LiveViewer::LiveViewer(const ViewerOptions& options)
    : options_(options), builder_(options.publish_hz, &slot_) {
  options_.Check();
  server_ = std::make_unique<ViewerServer>(options_, &slot_);
}

void LiveViewer::Linger() const {
  if (options_.linger_s <= 0.0) return;
  spdlog::info("viewer: serving the final map at {} for {:.0f} s (Ctrl-C ends it)", url(),
               options_.linger_s);
  // One sleep for the whole linger: the HTTP threads do the serving meanwhile.
  std::this_thread::sleep_for(std::chrono::duration<double>(options_.linger_s));
}

}  // namespace dropd::viewer
