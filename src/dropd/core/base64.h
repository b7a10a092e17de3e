#pragma once

// Standard base64 (RFC 4648, with padding), for pictures embedded as data: URLs (the viewer's
// frame events, the self-contained HTML report).

#include <cstdint>
#include <string>
#include <vector>

namespace dropd {

std::string Base64Encode(const std::vector<std::uint8_t>& bytes);

}  // namespace dropd
