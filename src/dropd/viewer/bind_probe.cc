#include "dropd/viewer/bind_probe.h"

#include <netdb.h>
#include <sys/socket.h>
#include <unistd.h>

#include <cerrno>
#include <cstring>

namespace dropd::viewer {
namespace {

std::string Reason(int error, const std::string& host, int port) {
  if (error == EADDRINUSE) {
    return "port " + std::to_string(port) + " on " + host +
           " is already in use (another dropd viewer or server?); choose another with "
           "--viewer-port, or --viewer-port 0 for any free one";
  }
  if (error == EADDRNOTAVAIL) return "'" + host + "' is not an address of this machine";
  if (error == EACCES) return "port " + std::to_string(port) + " needs root; use one above 1023";
  return "cannot listen on " + host + ":" + std::to_string(port) + ": " + std::strerror(error);
}

}  // namespace

std::string BindFailureReason(const std::string& host, int port) {
  addrinfo hints{};
  hints.ai_family = AF_UNSPEC;
  hints.ai_socktype = SOCK_STREAM;
  hints.ai_flags = AI_PASSIVE;
  addrinfo* found = nullptr;
  const std::string service = std::to_string(port);
  if (const int rc = getaddrinfo(host.c_str(), service.c_str(), &hints, &found); rc != 0) {
    return "cannot resolve the address '" + host + "': " + gai_strerror(rc);
  }
  int error = 0;
  for (addrinfo* a = found; a != nullptr; a = a->ai_next) {
    const int fd = socket(a->ai_family, a->ai_socktype, a->ai_protocol);
    if (fd < 0) {
      error = errno;
      continue;
    }
    const int yes = 1;
    setsockopt(fd, SOL_SOCKET, SO_REUSEADDR, &yes, sizeof(yes));
    const bool bound = bind(fd, a->ai_addr, a->ai_addrlen) == 0;
    error = bound ? 0 : errno;
    close(fd);
    if (bound) break;
  }
  freeaddrinfo(found);
  return error == 0 ? std::string() : Reason(error, host, port);
}

}  // namespace dropd::viewer
