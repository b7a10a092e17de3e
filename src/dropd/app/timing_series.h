#pragma once

// Every frame's module timings of a run, for the medians and percentiles of metrics.json. Those
// need all values, and a run may be hours of camera input, so the values live in an anonymous
// temporary file (deleted by the system when it is closed, also on a crash), not in memory:
// each Add() buffers one small record per module and writes the buffer out every few thousand
// records. Values() reads one module's series back, exactly (binary doubles), in frame order.
// Without a usable temporary folder the records stay in memory (logged once): a run never fails
// for its statistics.

#include <cstdint>
#include <map>
#include <memory>
#include <string>
#include <vector>

namespace dropd::app {

class TimingSeries {
 public:
  TimingSeries();
  ~TimingSeries();
  TimingSeries(TimingSeries&&) noexcept;
  TimingSeries& operator=(TimingSeries&&) noexcept;

  // One frame's timings (module -> ms). A module missing from a frame has no value for it.
  void Add(const std::map<std::string, double>& timings_ms);

  // Every module seen, sorted.
  std::vector<std::string> Keys() const;
  // The values of `key` in the order they were added; empty for an unknown key.
  std::vector<double> Values(const std::string& key) const;

  std::size_t records() const { return records_; }
  bool spilled_to_disk() const { return fd_ >= 0; }

 private:
  struct Record {  // no padding: every byte written is initialised
    std::uint32_t key = 0;
    std::uint32_t reserved = 0;
    double value = 0.0;
  };

  void Spill();

  int fd_ = -1;                  // the temporary file; -1: records stay in `pending_`
  bool writable_ = true;         // false after a failed write: the rest stays in `pending_`
  std::size_t spilled_ = 0;      // records in the file
  std::size_t records_ = 0;      // records in all
  std::vector<Record> pending_;  // not written yet
  std::map<std::string, std::uint32_t> ids_;
};

}  // namespace dropd::app
