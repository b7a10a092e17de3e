// keypoint_bench: per-frame latency of keypoint detection + ORB description on the real fr1/xyz
// clip, Key.Net against ORB, at the paper's feature budgets, plus spatial coverage and peak memory.
// Images are read with cv::imread from <clip>/rgb.txt. Results go to stdout as a Markdown table
// (recorded in docs/benchmarks.md).
//
//   keypoint_bench [--clip DIR] [--budgets 1000,2000,3000] [--threads 1] [--repeat 1]
//                  [--levels 5] [--scale-factor 1.2] [--base-scale 1] [--independent]

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>

#include <cstdio>
#include <ctime>
#include <fstream>
#include <sstream>

#include "dropd/core/resource_paths.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_factory.h"

namespace {

using dropd::perception::KeypointDetector;

std::vector<cv::Mat> LoadClip(const std::filesystem::path& clip) {
  std::vector<cv::Mat> frames;
  std::ifstream list(clip / "rgb.txt");
  std::string line;
  while (std::getline(list, line)) {
    if (line.empty() || line[0] == '#') continue;
    std::istringstream fields(line);
    std::string stamp;
    std::string file;
    if (!(fields >> stamp >> file)) continue;
    cv::Mat gray = cv::imread((clip / file).string(), cv::IMREAD_GRAYSCALE);
    if (!gray.empty()) frames.push_back(gray);
  }
  return frames;
}

// CPU time of the whole process (all threads), to tell computation from waiting on a loaded
// machine: wall time above CPU time means the cores were busy with other work.
double ProcessCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_PROCESS_CPUTIME_ID, &t);
  return static_cast<double>(t.tv_sec) * 1e3 + static_cast<double>(t.tv_nsec) * 1e-6;
}

double PeakRssMb() {
  rusage usage{};
  getrusage(RUSAGE_SELF, &usage);
  return static_cast<double>(usage.ru_maxrss) / 1024.0;  // Linux reports KiB
}

struct Result {
  std::vector<double> detect_ms;
  std::vector<double> detect_cpu_ms;
  std::vector<double> describe_ms;
  std::vector<double> total_ms;
  std::vector<double> coverage;
  std::vector<double> count;
};

Result Run(KeypointDetector& detector, const std::vector<cv::Mat>& frames, int budget, int repeat) {
  const dropd::perception::OrbDescriptorExtractor extractor;
  Result r;
  detector.Detect(frames.front(), budget);  // warm-up: page faults, first-touch allocations
  for (int rep = 0; rep < repeat; ++rep) {
    for (const cv::Mat& gray : frames) {
      dropd::Stopwatch total;
      const double cpu0 = ProcessCpuMs();
      std::vector<cv::KeyPoint> kps = detector.Detect(gray, budget);
      const double detect = total.ElapsedMs();
      r.detect_cpu_ms.push_back(ProcessCpuMs() - cpu0);
      dropd::Stopwatch describe;
      const cv::Mat desc = extractor.Compute(gray, &kps);
      r.describe_ms.push_back(describe.ElapsedMs());
      r.detect_ms.push_back(detect);
      r.total_ms.push_back(total.ElapsedMs());
      r.coverage.push_back(dropd::perception::KeypointCoverage(kps, gray.size()));
      r.count.push_back(static_cast<double>(kps.size()));
    }
  }
  return r;
}

void PrintRow(const std::string& name, int budget, const Result& r) {
  using namespace dropd::stats;
  std::printf("| %-28s | %5d | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f | %7.1f | %6.0f | %5.3f |\n",
              name.c_str(), budget, Median(r.detect_ms), Percentile(r.detect_ms, 90),
              Median(r.detect_cpu_ms), Median(r.describe_ms), Median(r.total_ms),
              Percentile(r.total_ms, 90), Mean(r.count), Mean(r.coverage));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Key.Net vs ORB keypoint latency on the fr1/xyz clip"};
  std::string clip;
  std::vector<int> budgets = {1000, 2000, 3000};
  int threads = 1;
  int repeat = 1;
  bool independent = false;
  int levels = 5;
  double scale_factor = 1.2;
  double base_scale = 1.0;
  bool compare_direct = false;
  bool skip_orb = false;
  app.add_option("--clip", clip, "TUM folder (default $DROPD_DATA/rgbd_dataset_freiburg1_xyz)");
  app.add_option("--budgets", budgets, "feature budgets")->delimiter(',');
  app.add_option("--threads", threads, "Key.Net convolution threads");
  app.add_option("--repeat", repeat, "passes over the clip");
  app.add_flag("--independent", independent,
               "also time Key.Net without feature sharing (factor 1.25)");
  app.add_option("--levels", levels, "Key.Net pyramid levels");
  app.add_option("--scale-factor", scale_factor, "Key.Net pyramid factor");
  app.add_option("--base-scale", base_scale, "Key.Net level-0 downscale (speed trade-off)");
  app.add_flag(
      "--compare-direct", compare_direct,
      "also time Key.Net with the direct convolution only (keypoints.keynet.winograd off)");
  app.add_flag("--skip-orb", skip_orb, "do not time ORB");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);

  if (clip.empty()) clip = dropd::FindData(dropd::kTumFr1XyzClip).value_or("").string();
  const std::vector<cv::Mat> frames = clip.empty() ? std::vector<cv::Mat>() : LoadClip(clip);
  if (frames.empty()) {
    std::fprintf(stderr, "no frames in '%s': set DROPD_DATA or --clip\n", clip.c_str());
    return 2;
  }
  std::printf("%zu frames %dx%d, Key.Net threads %d, peak RSS after loading %.0f MB\n\n",
              frames.size(), frames[0].cols, frames[0].rows, threads, PeakRssMb());
  std::printf(
      "| detector | budget | detect med ms | detect p90 | detect CPU med | describe med | total "
      "med "
      "| total p90 | kps | coverage |\n|---|---|---|---|---|---|---|---|---|---|\n");
  for (const int budget : budgets) {
    dropd::perception::KeypointOptions options;
    options.keynet.num_threads = threads;
    options.keynet.num_levels = levels;
    options.keynet.scale_factor = scale_factor;
    options.keynet.base_scale = base_scale;
    options.detector = "keynet";
    auto keynet = dropd::perception::MakeKeypointDetector(options);
    char name[96];
    std::snprintf(name, sizeof(name), "keynet %d lv x%.2f base 1/%.2g, %d thr", levels,
                  scale_factor, base_scale, threads);
    PrintRow(name, budget, Run(*keynet, frames, budget, repeat));
    if (compare_direct) {
      options.keynet.winograd = false;
      auto direct = dropd::perception::MakeKeypointDetector(options);
      PrintRow("keynet, direct convolution only", budget, Run(*direct, frames, budget, repeat));
      options.keynet.winograd = true;
      PrintRow(name, budget, Run(*keynet, frames, budget, repeat));  // again: load drifts
    }
    if (independent) {
      options.keynet.scale_factor = 1.25;  // not a power of 1.2: one network pass per level
      auto slow = dropd::perception::MakeKeypointDetector(options);
      PrintRow("keynet 5 lv x1.25 (per level)", budget, Run(*slow, frames, budget, repeat));
    }
    if (skip_orb) continue;
    options.detector = "orb";
    auto orb = dropd::perception::MakeKeypointDetector(options);
    PrintRow("orb 8 lv x1.2", budget, Run(*orb, frames, budget, repeat));
  }
  std::printf("\npeak RSS %.0f MB\n", PeakRssMb());
  return 0;
}
