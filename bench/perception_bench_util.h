#pragma once

// Helpers of the perception benchmarks: frames of a TUM clip read straight from rgb.txt with
// cv::imread (so the io layer's timing never enters a measurement), timing summaries and peak
// resident memory.

#include <sys/resource.h>

#include <opencv2/imgcodecs.hpp>

#include <algorithm>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "dropd/core/statistics.h"

namespace dropd::bench {

// Images listed in <clip>/rgb.txt, in order (BGR, CV_8UC3); stops at the first missing file.
inline std::vector<cv::Mat> LoadTumImages(const std::string& clip) {
  std::vector<cv::Mat> images;
  std::ifstream list(clip + "/rgb.txt");
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    double stamp = 0.0;
    std::string path;
    if (!(fields >> stamp >> path)) continue;
    cv::Mat image = cv::imread(clip + "/" + path, cv::IMREAD_COLOR);
    if (image.empty()) break;
    images.push_back(image);
  }
  return images;
}

// Peak resident set size of this process so far, in MiB (Linux reports ru_maxrss in KiB).
inline double PeakRssMiB() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

// User + system CPU time of this process so far (all threads), in milliseconds. Per-frame CPU time
// is much less sensitive than wall time to other processes competing for the cores.
inline double ProcessCpuMs() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  auto ms = [](const timeval& t) { return t.tv_sec * 1e3 + t.tv_usec * 1e-3; };
  return ms(usage.ru_utime) + ms(usage.ru_stime);
}

struct TimingSummary {
  double median_ms = 0.0;
  double p90_ms = 0.0;
  double mean_ms = 0.0;
  double min_ms = 0.0;
  std::size_t samples = 0;
  double cpu_ms_per_frame = 0.0;  // 0 when not measured
};

inline TimingSummary Summarize(const std::vector<double>& ms) {
  return {stats::Median(ms), stats::Percentile(ms, 90.0), stats::Mean(ms), stats::Min(ms),
          ms.size()};
}

inline void PrintRow(const std::string& name, const TimingSummary& t, double load_ms) {
  std::printf(
      "%-34s frames %3zu  median %8.1f ms  p90 %8.1f ms  min %8.1f ms  cpu/frame %8.1f ms  "
      "load %7.0f ms  peak RSS %7.1f MiB\n",
      name.c_str(), t.samples, t.median_ms, t.p90_ms, t.min_ms, t.cpu_ms_per_frame, load_ms,
      PeakRssMiB());
}

}  // namespace dropd::bench
