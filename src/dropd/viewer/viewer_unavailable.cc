// ViewerServer when dropd was configured without cpp-httplib: the snapshot code is still built
// (and tested), but asking for the viewer is a configuration error that says how to get it.

#include "dropd/core/errors.h"
#include "dropd/viewer/viewer_server.h"

namespace dropd::viewer {

struct ViewerServer::Impl {};

ViewerServer::ViewerServer(const ViewerOptions&, SnapshotSlot*) {
  throw ConfigError("viewer.enabled",
                    "this dropd was built without the live viewer: install libcpp-httplib-dev "
                    "(scripts/install_deps.sh), then re-run cmake and rebuild");
}

ViewerServer::~ViewerServer() = default;

int ViewerServer::port() const { return 0; }

std::string ViewerServer::url() const { return ""; }

void ViewerServer::Stop() {}

bool ViewerAvailable() { return false; }

}  // namespace dropd::viewer
