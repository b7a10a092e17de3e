#pragma once

// Why a listening socket cannot be opened on an address and port: cpp-httplib only reports that
// binding failed, and "port 8080 is already in use" is worth telling apart from a mistyped address.

#include <string>

namespace dropd::viewer {

// Tries to bind a TCP socket to host:port as a server would (SO_REUSEADDR, so only a live
// listener blocks it) and closes it again. Empty when binding works, else the reason.
std::string BindFailureReason(const std::string& host, int port);

}  // namespace dropd::viewer
