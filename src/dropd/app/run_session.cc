#include "dropd/app/run_session.h"

#include <spdlog/spdlog.h>

#include <exception>
#include <thread>

#include "dropd/core/bounded_queue.h"
#include "dropd/core/stopwatch.h"

namespace dropd::app {
namespace {

// Capacity of the front end -> tracking queue: one frame in flight is enough to overlap them.
constexpr std::size_t kFeatureQueueCapacity = 2;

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
  log.timings_ms = item.features.timings_ms;
  log.error = item.features.error;
  const slam::TrackingResult result = pipeline.slam().Track(item.features);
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
  if (hooks.inspect) hooks.inspect(item.features, item.input, result.dropped_by_geometry);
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

}  // namespace

RunResult RunSession(Pipeline& pipeline, const RunConfig& config, const RunHooks& hooks) {
  RunResult result;
  Stopwatch wall;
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
    result.frames.push_back(Track(pipeline, item, hooks));
    if (hooks.progress) hooks.progress(result.frames.size(), total);
    if (hooks.periodic && result.frames.size() % static_cast<std::size_t>(config.flush_every_frames) == 0) {
      hooks.periodic();
    }
  };

  if (!config.pipelined) {
    while (within_budget(result.frames.size()) && !Stopped(hooks)) {
      auto input = reader.Next();
      if (!input) break;
      consume(RunFrontend(pipeline, std::move(*input)));
    }
  } else {
    BoundedQueue<Processed> queue(kFeatureQueueCapacity);
    std::exception_ptr producer_error;
    std::thread producer([&] {
      try {
        std::size_t produced = 0;
        while (within_budget(produced) && !Stopped(hooks)) {
          auto input = reader.Next();
          if (!input) break;
          if (!queue.Push(RunFrontend(pipeline, std::move(*input)))) break;
          ++produced;
        }
      } catch (...) {
        producer_error = std::current_exception();
      }
      queue.Close();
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
  result.interrupted = Stopped(hooks);
  if (result.interrupted) spdlog::warn("interrupted after {} frames; writing results", result.frames.size());
  pipeline.slam().Finish();
  result.wall_seconds = wall.ElapsedSeconds();
  return result;
}

}  // namespace dropd::app
