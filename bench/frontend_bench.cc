// frontend_bench: latency of the whole DropD front end (depth + Key.Net/ORB keypoints with ORB
// descriptors + instance segmentation, fused into a FeatureFrame) per frame on the real fr1/xyz
// clip, with the modules in parallel on `--threads` workers, plus the median time of each module
// and the peak memory. Markdown to stdout (recorded in docs/benchmarks.md).
//
//   frontend_bench [--clip DIR] [--depth fastdepth] [--masks yolo] [--keypoints keynet]
//                  [--budgets 1000,2000,3000] [--threads 2] [--repeat 1] [--dnn-threads 0]

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>
#include <map>

#include "dropd/core/resource_paths.h"
#include "dropd/core/statistics.h"
#include "dropd/frontend/frontend.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/perception_factory.h"

namespace {

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;
}

double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

struct Args {
  std::string clip;
  std::string depth = "fastdepth";
  std::string masks = "yolo";
  std::string keypoints = "keynet";
  std::vector<int> budgets = {1000};
  int threads = 2;
  int repeat = 1;
  int dnn_threads = 0;  // OpenCV DNN / libtorch threads per network, 0 = the library's default
};

void RunBudget(const Args& args, int budget) {
  dropd::io::TumRgbdReader reader(args.clip);
  dropd::perception::DepthEstimatorOptions depth_options;
  depth_options.model = args.depth;
  depth_options.num_threads = args.dnn_threads;
  dropd::perception::SegmenterOptions seg_options;
  seg_options.model = args.masks;
  seg_options.num_threads = args.dnn_threads;
  dropd::perception::KeypointOptions kp_options;
  kp_options.detector = args.keypoints;
  kp_options.budget = budget;
  dropd::frontend::Frontend::Options options;
  options.num_threads = args.threads;
  options.feature_budget = budget;
  dropd::frontend::Frontend frontend(*reader.Camera(),
                                     dropd::perception::MakeDepthEstimator(depth_options),
                                     dropd::perception::MakeKeypointDetector(kp_options),
                                     dropd::perception::MakeSegmenter(seg_options), {}, options);
  std::map<std::string, std::vector<double>> ms;
  std::vector<double> cpu;
  std::vector<double> kept;
  bool warm = false;
  for (int rep = 0; rep < args.repeat; ++rep) {
    reader.Seek(0);
    while (auto frame = reader.Next()) {
      if (!warm) {  // first frame: model warm-up, allocations
        frontend.Process(*frame);
        warm = true;
      }
      const double cpu0 = ProcessCpuMs();
      const dropd::frontend::FeatureFrame out = frontend.Process(*frame);
      cpu.push_back(ProcessCpuMs() - cpu0);
      for (const auto& [key, value] : out.timings_ms) ms[key].push_back(value);
      kept.push_back(static_cast<double>(out.size()));
    }
  }
  using dropd::stats::Median;
  const auto med = [&](const char* key) { return ms.count(key) ? Median(ms[key]) : 0.0; };
  std::printf("| %d | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.1f | %.0f | %.0f |\n", budget,
              med("total"), dropd::stats::Percentile(ms["total"], 90), Median(cpu), med("depth"),
              med("keypoints"), med("descriptors"), med("segmentation"), dropd::stats::Mean(kept),
              PeakRssMb());
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Whole front-end latency on the fr1/xyz clip"};
  Args args;
  app.add_option("--clip", args.clip,
                 "TUM folder (default $DROPD_DATA/rgbd_dataset_freiburg1_xyz)");
  app.add_option("--depth", args.depth, "fastdepth | sensor | model file");
  app.add_option("--masks", args.masks, "yolo | selfie | none | model file");
  app.add_option("--keypoints", args.keypoints, "keynet | orb");
  app.add_option("--budgets", args.budgets, "feature budgets")->delimiter(',');
  app.add_option("--threads", args.threads, "front-end worker threads (0 = sequential)");
  app.add_option("--repeat", args.repeat, "passes over the clip");
  app.add_option("--dnn-threads", args.dnn_threads,
                 "threads inside each network (0 = library default; 1 avoids oversubscribing)");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  if (args.clip.empty()) {
    const auto found = dropd::FindData(dropd::kTumFr1XyzClip);
    if (!found) {
      std::fprintf(stderr, "set DROPD_DATA or --clip\n");
      return 2;
    }
    args.clip = found->string();
  }
  std::printf("front end: depth %s, segmentation %s, keypoints %s, %d threads, clip %s\n\n",
              args.depth.c_str(), args.masks.c_str(), args.keypoints.c_str(), args.threads,
              args.clip.c_str());
  std::printf(
      "| budget | total med ms | total p90 | CPU/frame med | depth med | keypoints med | "
      "descriptors med | segmentation med | kept | peak RSS MB |\n"
      "|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int budget : args.budgets) RunBudget(args, budget);
  return 0;
}
