#pragma once

// Standard base64 (RFC 4648, with padding), for the frame picture inside a JSON event as a
// data: URL.

#include <cstdint>
#include <string>
#include <vector>

namespace dropd::viewer {

std::string Base64Encode(const std::vector<std::uint8_t>& bytes);

}  // namespace dropd::viewer
