// The hand-over between tracking and the viewer's HTTP threads: the slot keeps only the latest
// snapshot, wakes waiting readers at once (condition variable, no polling), never lets a reader
// block a publisher, and closes for good; the rate limiter and the options' key names.

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <chrono>
#include <future>
#include <memory>
#include <thread>

#include "dropd/core/errors.h"
#include "dropd/viewer/rate_limiter.h"
#include "dropd/viewer/snapshot_slot.h"
#include "dropd/viewer/viewer_options.h"

namespace dropd::viewer {
namespace {

using std::chrono::milliseconds;
using ::testing::HasSubstr;

// Far longer than any wake-up takes: a reader still asleep after it was not woken.
constexpr milliseconds kLongWait{10000};
constexpr milliseconds kWokenWithin{5000};

std::shared_ptr<const Snapshot> Frame(std::size_t index) {
  auto s = std::make_shared<Snapshot>();
  s->frame_index = index;
  return s;
}

TEST(SnapshotSlotTest, LatestWinsAndVersionsCount) {
  SnapshotSlot slot;
  EXPECT_EQ(slot.Latest().version, 0u);
  EXPECT_EQ(slot.Latest().snapshot, nullptr);
  for (std::size_t i = 1; i <= 3; ++i) slot.Publish(Frame(i));
  const SnapshotSlot::Entry latest = slot.Latest();
  EXPECT_EQ(latest.version, 3u);
  ASSERT_NE(latest.snapshot, nullptr);
  EXPECT_EQ(latest.snapshot->frame_index, 3u);
}

TEST(SnapshotSlotTest, ReaderKeepsItsSnapshotWhilePublisherMovesOn) {
  SnapshotSlot slot;
  slot.Publish(Frame(1));
  const SnapshotSlot::Entry held = slot.Latest();  // a slow HTTP thread still serialising
  slot.Publish(Frame(2));
  EXPECT_EQ(held.snapshot->frame_index, 1u);
  EXPECT_EQ(held.snapshot.use_count(), 1);  // the slot let go of it; only the reader holds it
  EXPECT_EQ(slot.Latest().snapshot->frame_index, 2u);
}

TEST(SnapshotSlotTest, WaitingReaderWakesOnPublish) {
  SnapshotSlot slot;
  auto reader = std::async(std::launch::async, [&slot] {
    const auto start = std::chrono::steady_clock::now();
    const SnapshotSlot::Entry e = slot.WaitNewer(0, kLongWait);
    return std::make_pair(e, std::chrono::steady_clock::now() - start);
  });
  slot.Publish(Frame(7));
  const auto [entry, waited] = reader.get();
  EXPECT_EQ(entry.version, 1u);
  ASSERT_NE(entry.snapshot, nullptr);
  EXPECT_EQ(entry.snapshot->frame_index, 7u);
  EXPECT_LT(waited, kWokenWithin);
}

TEST(SnapshotSlotTest, WaitReturnsAtOnceWhenNewerIsHeldAndTimesOutOtherwise) {
  SnapshotSlot slot;
  slot.Publish(Frame(1));
  EXPECT_EQ(slot.WaitNewer(0, kLongWait).version, 1u);  // already newer: no wait
  const auto start = std::chrono::steady_clock::now();
  EXPECT_EQ(slot.WaitNewer(1, milliseconds(30)).version, 1u);
  EXPECT_GE(std::chrono::steady_clock::now() - start, milliseconds(25));
}

TEST(SnapshotSlotTest, CloseWakesEveryReader) {
  SnapshotSlot slot;
  std::vector<std::future<bool>> readers;
  for (int i = 0; i < 3; ++i) {
    readers.push_back(std::async(std::launch::async, [&slot] {
      slot.WaitNewer(0, kLongWait);
      return slot.closed();
    }));
  }
  slot.Close();
  for (auto& r : readers) {
    ASSERT_EQ(r.wait_for(kWokenWithin), std::future_status::ready);
    EXPECT_TRUE(r.get());
  }
}

TEST(RateLimiterTest, AcceptsAtMostHzPerSecond) {
  RateLimiter limiter(10.0);
  const auto t0 = RateLimiter::Clock::time_point{};
  EXPECT_TRUE(limiter.Accept(t0));  // the first frame always
  EXPECT_FALSE(limiter.Accept(t0 + milliseconds(50)));
  EXPECT_FALSE(limiter.Accept(t0 + milliseconds(99)));
  EXPECT_TRUE(limiter.Accept(t0 + milliseconds(100)));
  // 40 FPS for a second: 10 accepted.
  int accepted = 0;
  for (int i = 1; i <= 40; ++i) accepted += limiter.Accept(t0 + milliseconds(100 + i * 25));
  EXPECT_EQ(accepted, 10);
}

TEST(ViewerOptionsTest, DefaultsPassAndBadValuesNameTheirKey) {
  EXPECT_NO_THROW(ViewerOptions{}.Check());
  EXPECT_EQ(ViewerOptions{}.bind_address, "127.0.0.1");
  const auto key_of = [](const ViewerOptions& o) {
    try {
      o.Check();
    } catch (const ConfigError& e) {
      return e.key();
    }
    return std::string("none");
  };
  ViewerOptions o;
  o.port = 70000;
  EXPECT_EQ(key_of(o), "viewer.port");
  o = {};
  o.publish_hz = 0.5;
  EXPECT_EQ(key_of(o), "viewer.publish_hz");
  o = {};
  o.bind_address = "";
  EXPECT_EQ(key_of(o), "viewer.bind");
  o = {};
  o.linger_s = -1;
  EXPECT_EQ(key_of(o), "viewer.linger_s");
  o = {};
  o.jpeg_quality = 0;
  EXPECT_EQ(key_of(o), "viewer.jpeg_quality");
  o = {};
  o.http_threads = 1;
  EXPECT_EQ(key_of(o), "viewer.http_threads");
  EXPECT_THROW(RateLimiter(0.0), ConfigError);
}

}  // namespace
}  // namespace dropd::viewer
