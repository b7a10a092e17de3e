#include "dropd/core/process_resources.h"

#include <sys/resource.h>

#include <fstream>
#include <sstream>
#include <string>

namespace dropd {
namespace {

constexpr double kKibPerMib = 1024.0;
constexpr double kMicrosecondsPerSecond = 1e6;

double Seconds(const timeval& t) {
  return static_cast<double>(t.tv_sec) + static_cast<double>(t.tv_usec) / kMicrosecondsPerSecond;
}

}  // namespace

ProcessResources ReadProcessResources() {
  ProcessResources r;
  std::ifstream status("/proc/self/status");
  std::string line;
  while (std::getline(status, line)) {
    std::istringstream fields(line);
    std::string key;
    double kib = 0.0;
    fields >> key >> kib;  // "VmRSS:   123456 kB"
    if (key == "VmRSS:") r.rss_mib = kib / kKibPerMib;
    if (key == "VmHWM:") r.peak_rss_mib = kib / kKibPerMib;
  }
  rusage usage{};
  if (getrusage(RUSAGE_SELF, &usage) == 0) {
    r.cpu_seconds = Seconds(usage.ru_utime) + Seconds(usage.ru_stime);
  }
  return r;
}

}  // namespace dropd
