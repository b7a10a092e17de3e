#pragma once

// The hand-over point between the tracking thread and the viewer's HTTP threads: one slot holding
// the latest Snapshot. Publishing replaces it (latest wins, older ones are simply dropped) under a
// mutex held only for a pointer swap, so the tracking thread never waits for a slow page. Readers
// block on a condition variable until a newer snapshot than the one they sent arrives, the slot is
// closed, or a timeout passes (used for keep-alive comments on idle streams): no polling.

#include <chrono>
#include <condition_variable>
#include <cstdint>
#include <memory>
#include <mutex>

#include "dropd/viewer/snapshot.h"

namespace dropd::viewer {

class SnapshotSlot {
 public:
  struct Entry {
    std::uint64_t version = 0;  // 0: nothing published yet; increases by one per Publish
    std::shared_ptr<const Snapshot> snapshot;
  };

  // Replaces the held snapshot and wakes every waiting reader. Never waits for readers: a reader
  // holds its own reference, so the previous snapshot lives on until that reader is done.
  void Publish(std::shared_ptr<const Snapshot> snapshot);

  Entry Latest() const;

  // Waits until a snapshot newer than `seen_version` is held, Close() was called or `timeout`
  // passed. Returns the latest entry (its version equals `seen_version` on timeout).
  Entry WaitNewer(std::uint64_t seen_version, std::chrono::milliseconds timeout) const;

  // Wakes all readers for good: the server is stopping.
  void Close();
  bool closed() const;

 private:
  mutable std::mutex mutex_;
  mutable std::condition_variable changed_;
  Entry latest_;
  bool closed_ = false;
};

}  // namespace dropd::viewer
