#pragma once

// The viewer's own web files (src/dropd/viewer/web/), compiled into the binary by
// embed_assets.cmake so that dropd serves its page without looking for data files.

#include <string_view>

namespace dropd::viewer {

// Contents of the web file `name` ("index.html", "viewer.js"); empty when there is none.
std::string_view Asset(std::string_view name);

}  // namespace dropd::viewer
