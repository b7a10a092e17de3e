#pragma once

// What the running process uses: resident memory (now and peak, from /proc/self/status) and CPU
// time (user + system of all threads, getrusage). Benchmarks report CPU ms per frame beside wall
// time because on a shared machine wall time includes waiting for a core and CPU time does not.

namespace dropd {

struct ProcessResources {
  double rss_mib = 0.0;       // VmRSS: resident now
  double peak_rss_mib = 0.0;  // VmHWM: the high-water mark since the process started
  double cpu_seconds = 0.0;   // user + system, every thread
};

// Zeros for the memory fields where /proc is not available.
ProcessResources ReadProcessResources();

}  // namespace dropd
