// backend_bench: cost of the SLAM back end alone. The front end runs first over the whole
// sequence (its FeatureFrames are kept in memory), then the back end is fed those frames either
// as fast as it takes them or paced at a camera rate (--rate 30) with mapping and loop closing on
// their own threads. Reports tracking time per frame (median / p90 / p99 / max), local mapping
// time per keyframe, the keyframe queue length seen by tracking, the tracking time of frames
// tracked while a loop correction or global BA ran, peak memory, and how tracking cost grows with
// the map. Markdown to stdout (recorded in docs/benchmarks.md).
//
//   backend_bench --dataset DIR [--depth sensor|simulated:PRESET|fastdepth] [--keypoints orb]
//                 [--masks none|gt] [--features 1000] [--rate 30] [--sequential] [--buckets 5]

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <CLI/CLI.hpp>

#include <algorithm>
#include <chrono>
#include <cstdio>
#include <thread>
#include <vector>

#include "dropd/app/pipeline.h"
#include "dropd/app/run_options.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"

namespace {

using dropd::app::RunFlags;

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

struct Args {
  RunFlags run;
  double rate = 0.0;  // frames per second fed to the back end; 0 = as fast as it goes
  int buckets = 5;    // rows of the growth table
};

struct FrameSample {
  double tracking_ms = 0.0;
  std::size_t queue = 0;        // keyframes waiting for local mapping after this frame
  bool during_correction = false;
  std::size_t map_points = 0;   // sampled per bucket only (taking the map lock costs)
  bool lost = false;
};

std::vector<dropd::frontend::FeatureFrame> RunFrontEnd(dropd::app::Pipeline& pipeline) {
  std::vector<dropd::frontend::FeatureFrame> frames;
  while (auto input = pipeline.reader().Next()) frames.push_back(pipeline.frontend().Process(*input));
  return frames;
}

std::string Stats(const std::vector<double>& v) {
  if (v.empty()) return "| - | - | - | - |";
  char text[128];
  std::snprintf(text, sizeof(text), "| %.2f | %.2f | %.2f | %.2f |", dropd::stats::Median(v),
                dropd::stats::Percentile(v, 90.0), dropd::stats::Percentile(v, 99.0),
                *std::max_element(v.begin(), v.end()));
  return text;
}

void PrintReport(const Args& args, dropd::app::Pipeline& pipeline,
                 const std::vector<FrameSample>& samples, double wall_s, double frontend_s) {
  auto& slam = pipeline.slam();
  const auto mapper = slam.local_mapper().Stats();
  std::vector<double> tracking, during;
  std::size_t max_queue = 0, lost = 0;
  double queue_sum = 0.0;
  for (const auto& s : samples) {
    tracking.push_back(s.tracking_ms);
    if (s.during_correction) during.push_back(s.tracking_ms);
    max_queue = std::max(max_queue, s.queue);
    queue_sum += static_cast<double>(s.queue);
    lost += s.lost;
  }
  std::printf("## backend_bench: %s\n\n", args.run.dataset.c_str());
  std::printf("%zu frames (%zu lost), %zu keyframes, %zu map points; %s, input %s; front end "
              "precomputed in %.1f s, back end wall %.1f s; peak RSS %.0f MB\n\n",
              samples.size(), lost, slam.NumKeyFrames(), slam.NumMapPoints(),
              args.run.sequential ? "sequential" : "threaded",
              args.rate > 0 ? (std::to_string(static_cast<int>(args.rate)) + " FPS").c_str()
                            : "unpaced",
              frontend_s, wall_s, PeakRssMb());
  std::printf("| ms | median | p90 | p99 | max |\n|---|---|---|---|---|\n");
  std::printf("| tracking per frame %s\n", Stats(tracking).c_str());
  std::printf("| local mapping per keyframe %s\n", Stats(mapper.keyframe_ms).c_str());
  std::printf("| local BA per keyframe %s\n", Stats(mapper.ba_ms).c_str());
  std::printf("| tracking during loop correction / global BA (%zu frames) %s\n\n", during.size(),
              Stats(during).c_str());
  std::printf("keyframe queue after tracking: max %zu, mean %.2f\n\n", max_queue,
              samples.empty() ? 0.0 : queue_sum / samples.size());
  if (auto* loop = slam.loop_closer()) {
    const auto s = loop->Stats();
    for (const auto& e : s.loops) {
      std::printf("loop %zu -> %zu: correction %.3f m, essential graph %.0f ms\n",
                  e.current_keyframe, e.loop_keyframe, e.correction_translation,
                  e.essential_graph_ms);
    }
  }
  const int buckets = std::max(1, args.buckets);
  const std::size_t per = (samples.size() + buckets - 1) / buckets;
  std::printf("\n| frames | map points at end | tracking median ms | p90 ms |\n|---|---|---|---|\n");
  for (std::size_t b = 0; b * per < samples.size(); ++b) {
    const std::size_t end = std::min(samples.size(), (b + 1) * per);
    std::vector<double> part;
    for (std::size_t i = b * per; i < end; ++i) part.push_back(samples[i].tracking_ms);
    std::printf("| %zu-%zu | %zu | %.2f | %.2f |\n", b * per, end - 1, samples[end - 1].map_points,
                dropd::stats::Median(part), dropd::stats::Percentile(part, 90.0));
  }
}

int Run(const Args& args) {
  dropd::RunConfig config = dropd::app::ResolveRunConfig(args.run);
  config.slam.threaded = !args.run.sequential;
  dropd::app::Pipeline pipeline(config);
  const dropd::Stopwatch frontend_watch;
  const auto frames = RunFrontEnd(pipeline);
  const double frontend_s = frontend_watch.ElapsedSeconds();
  auto& slam = pipeline.slam();
  const std::size_t bucket = std::max<std::size_t>(1, frames.size() / std::max(1, args.buckets));
  std::vector<FrameSample> samples;
  const auto start = std::chrono::steady_clock::now();
  for (std::size_t i = 0; i < frames.size(); ++i) {
    if (args.rate > 0) {
      // Pacing the input like a camera is the point of the benchmark, not a polling loop.
      std::this_thread::sleep_until(start + std::chrono::duration<double>(i / args.rate));
    }
    const auto result = slam.Track(frames[i]);
    FrameSample s;
    s.tracking_ms = result.tracking_ms;
    s.lost = result.state == dropd::slam::TrackingState::kLost;
    s.queue = slam.local_mapper().QueueSize();
    s.during_correction = slam.loop_closer() != nullptr && slam.loop_closer()->CorrectionInProgress();
    if ((i + 1) % bucket == 0 || i + 1 == frames.size()) s.map_points = slam.NumMapPoints();
    samples.push_back(s);
  }
  slam.Finish();
  const double wall_s =
      std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
  // Bucket ends without a sample (a bucket size that does not divide) take the latest count.
  for (std::size_t i = 1; i < samples.size(); ++i) {
    if (samples[i].map_points == 0) samples[i].map_points = samples[i - 1].map_points;
  }
  PrintReport(args, pipeline, samples, wall_s, frontend_s);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("Back-end cost per frame: tracking, local mapping, loop correction, memory");
  Args args;
  args.run.depth = "sensor";
  args.run.keypoints = "orb";
  args.run.masks = "none";
  dropd::app::AddRunFlags(&app, &args.run);
  app.add_option("--rate", args.rate, "Feed frames at this rate (FPS); 0 = unpaced");
  app.add_option("--buckets", args.buckets, "Rows of the growth table");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    return Run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "backend_bench: %s\n", e.what());
    return 2;
  }
}
