#include "dropd/viewer/snapshot_slot.h"

#include <utility>

namespace dropd::viewer {

void SnapshotSlot::Publish(std::shared_ptr<const Snapshot> snapshot) {
  {
    std::lock_guard lock(mutex_);
    latest_.snapshot.swap(snapshot);
    ++latest_.version;
  }
  changed_.notify_all();
  // `snapshot` now holds the previous one; if no reader still uses it, it is freed here, outside
  // the lock.
}

SnapshotSlot::Entry SnapshotSlot::Latest() const {
  std::lock_guard lock(mutex_);
  return latest_;
}

SnapshotSlot::Entry SnapshotSlot::WaitNewer(std::uint64_t seen_version,
                                            std::chrono::milliseconds timeout) const {
  std::unique_lock lock(mutex_);
  changed_.wait_for(lock, timeout, [&] { return closed_ || latest_.version > seen_version; });
  return latest_;
}

void SnapshotSlot::Close() {
  {
    std::lock_guard lock(mutex_);
    closed_ = true;
  }
  changed_.notify_all();
}

bool SnapshotSlot::closed() const {
  std::lock_guard lock(mutex_);
  return closed_;
}

}  // namespace dropd::viewer
