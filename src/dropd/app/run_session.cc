#include "dropd/app/run_session.h"

#include <spdlog/spdlog.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <exception>
#include <thread>

#include "dropd/core/bounded_queue.h"
#include "dropd/core/process_resources.h"
#include "dropd/core/stopwatch.h"

namespace dropd::app {
namespace {

// Capacity of the front end -> tracking queue: one frame in flight is enough to overlap them.
constexpr std::size_t kFeatureQueueCapacity = 2;
// Live mode: one pending camera frame (a newer one replaces it) and one processed frame waiting for
// tracking, so the front end stalls, and frames drop at the source, as soon as tracking lags.
constexpr std::size_t kLiveFrameSlots = 1;
constexpr std::size_t kLiveFeatureQueueCapacity = 1;

struct Processed {
  frontend::FeatureFrame features;
  io::InputFrame input;
};

FrameLog Track(Pipeline& pipeline, const Processed& item, const RunHooks& hooks) {
  FrameLog log;
  log.index = item.features.index;
  log.timestamp = item.features.timestamp;
  log.keypoints = static_cast<int>(item.features.size());
  log.removed_dynamic = item.features.num_removed_dynamic;
  log.without_depth = item.features.num_without_depth;
  log.depth_skipped = item.features.depth_skipped;
  log.timings_ms = item.features.timings_ms;
  log.error = item.features.error;
  const slam::TrackingResult result = pipeline.slam().Track(item.features);
  if (result.wants_depth) pipeline.frontend().RequestDepth();
  if (hooks.tracked) hooks.tracked(item.features, result);
  log.state = slam::TrackingStateName(result.state);
  log.method = result.method;
  log.matches = result.matches;
  log.inliers = result.inliers;
  log.keyframe = result.new_keyframe != nullptr;
  log.depth_scale = result.depth_scale;
  log.depth_sigma_factor = result.depth_sigma_factor;
  log.dropped_geometry = result.dropped_geometry;
  log.culled_dynamic_points = result.culled_dynamic_points;
  log.kept_static_instance = result.kept_static_instance();
  log.culled_instance_points = result.culled_instance_points;
  log.removed_dynamic -= result.kept_static_instance();
  if (hooks.inspect) hooks.inspect(item.features, item.input, result);
  log.timings_ms["tracking"] = result.tracking_ms;
  return log;
}

Processed RunFrontend(Pipeline& pipeline, io::InputFrame input) {
  Processed item;
  item.features = pipeline.frontend().Process(input);
  item.input = std::move(input);
  return item;
}

bool Stopped(const RunHooks& hooks) { return hooks.stop != nullptr && hooks.stop->load(); }

MemorySample SampleMemory(Pipeline& pipeline, std::size_t frames) {
  MemorySample sample;
  sample.frames = frames;
  sample.rss_mib = ReadProcessResources().rss_mib;
  sample.keyframes = pipeline.slam().NumKeyFrames();
  sample.map_points = pipeline.slam().NumMapPoints();
  return sample;
}

// Runs `body`, closing `queue` when it ends however it ends, and keeps its exception for the
// thread that joins it.
template <typename Queue, typename Body>
std::thread StageThread(Queue& queue, std::exception_ptr& error, Body body) {
  return std::thread([&queue, &error, body] {
    try {
      body();
    } catch (...) {
      error = std::current_exception();
    }
    queue.Close();
  });
}

// Live mode: the source thread reads frames at `config.live_rate` times their timestamps' pace
// (0: as fast as the reader delivers) into a slot a newer frame overwrites; a front-end thread
// takes the newest frame whenever it is free; tracking runs on the calling thread.
LiveStats RunLive(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks,
                  const std::function<void(const Processed&)>& consume) {
  using Clock = std::chrono::steady_clock;
  BoundedQueue<io::InputFrame> slot(kLiveFrameSlots);
  BoundedQueue<Processed> features(kLiveFeatureQueueCapacity);
  std::atomic<std::size_t> frames_in{0}, dropped{0};
  std::exception_ptr source_error, frontend_error;
  const Clock::time_point start = Clock::now();
  std::thread source = StageThread(slot, source_error, [&] {
    std::optional<Timestamp> first;
    while ((config.max_frames == 0 || frames_in < config.max_frames) && !Stopped(hooks) &&
           !slot.closed()) {  // closed: tracking failed
      auto input = pipeline.reader().Next();
      if (!input) break;
      if (!first) first = input->timestamp;
      if (config.live_rate > 0.0) {
        const std::chrono::duration<double> due((input->timestamp - *first) / config.live_rate);
        std::this_thread::sleep_until(start + std::chrono::duration_cast<Clock::duration>(due));
      }
      ++frames_in;
      dropped += slot.PushDropOldest(std::move(*input));
    }
  });
  std::thread frontend = StageThread(features, frontend_error, [&] {
    while (auto input = slot.Pop()) {
      if (!features.Push(RunFrontend(pipeline, std::move(*input)))) break;
    }
  });
  std::size_t processed = 0;
  const auto join = [&] {
    slot.Close();
    features.Close();
    source.join();
    frontend.join();
  };
  try {
    while (auto item = features.Pop()) {
      consume(*item);
      ++processed;
    }
  } catch (...) {
    join();
    throw;
  }
  join();
  if (source_error) std::rethrow_exception(source_error);
  if (frontend_error) std::rethrow_exception(frontend_error);
  LiveStats live;
  live.frames_in = frames_in;
  live.frames_processed = processed;
  // Replaced in the slot, plus what an interruption left in the channels.
  live.frames_dropped = std::max(dropped.load(), live.frames_in - processed);
  live.seconds = std::chrono::duration<double>(Clock::now() - start).count();
  if (live.seconds > 0.0) {
    live.sustained_fps = static_cast<double>(processed) / live.seconds;
    live.input_fps = static_cast<double>(live.frames_in) / live.seconds;
  }
  return live;
}

void RunPipelined(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks,
                  const std::function<void(const Processed&)>& consume) {
  BoundedQueue<Processed> queue(kFeatureQueueCapacity);
  std::exception_ptr producer_error;
  std::thread producer = StageThread(queue, producer_error, [&] {
    std::size_t produced = 0;
    while ((config.max_frames == 0 || produced < config.max_frames) && !Stopped(hooks)) {
      auto input = pipeline.reader().Next();
      if (!input) break;
      if (!queue.Push(RunFrontend(pipeline, std::move(*input)))) break;
      ++produced;
    }
  });
  try {
    while (auto item = queue.Pop()) consume(*item);
  } catch (...) {
    queue.Close();
    producer.join();
    throw;
  }
  producer.join();
  if (producer_error) std::rethrow_exception(producer_error);
}

}  // namespace

RunResult RunSession(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks) {
  RunResult result;
  Stopwatch wall;
  const double cpu_start = ReadProcessResources().cpu_seconds;
  io::SequenceReader& reader = pipeline.reader();
  if (config.start_frame > 0 && !reader.Seek(config.start_frame)) {
    throw ConfigError("run.start_frame", "cannot start at frame " + std::to_string(config.start_frame));
  }
  std::optional<std::size_t> total = reader.NumFrames();
  if (total) total = *total > config.start_frame ? *total - config.start_frame : 0;
  if (total && config.max_frames > 0) total = std::min(*total, config.max_frames);
  const auto within_budget = [&](std::size_t done) {
    return config.max_frames == 0 || done < config.max_frames;
  };
  const auto consume = [&](const Processed& item) {
    const FrameLog log = Track(pipeline, item, hooks);
    result.frames.Add(log);
    if (hooks.logged) hooks.logged(log);
    const std::size_t done = result.frames.frames();
    if (hooks.progress) hooks.progress(done, total);
    if (done % static_cast<std::size_t>(config.flush_every_frames) == 0) {
      if (hooks.periodic) hooks.periodic();
      result.memory.push_back(SampleMemory(pipeline, done));
    }
  };

  if (config.live) {
    result.live = RunLive(pipeline, config, hooks, consume);
  } else if (!config.pipelined) {
    while (within_budget(result.frames.frames()) && !Stopped(hooks)) {
      auto input = reader.Next();
      if (!input) break;
      consume(RunFrontend(pipeline, std::move(*input)));
    }
  } else {
    RunPipelined(pipeline, config, hooks, consume);
  }
  result.interrupted = Stopped(hooks);
  if (result.interrupted) {
    spdlog::warn("interrupted after {} frames; writing results", result.frames.frames());
  }
  pipeline.slam().Finish();
  result.memory.push_back(SampleMemory(pipeline, result.frames.frames()));
  result.wall_seconds = wall.ElapsedSeconds();
  result.cpu_seconds = ReadProcessResources().cpu_seconds - cpu_start;
  return result;
}

}  // namespace dropd::app
