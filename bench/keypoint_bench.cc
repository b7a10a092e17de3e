// keypoint_bench: per-frame latency of keypoint detection + ORB description on the real fr1/xyz
// clip, Key.Net against ORB, at the paper's feature budgets, plus spatial coverage and peak memory.
// Images are read with cv::imread from <clip>/rgb.txt. Results go to stdout as a Markdown table
// (recorded in docs/benchmarks.md).
//
//   keypoint_bench [--clip DIR] [--budgets 1000,2000,3000] [--threads 1] [--repeat 1]
//                  [--levels 5] [--scale-factor 1.2] [--base-scale 1] [--independent]
//                  [--score-scales 1.44,2] [--refine-radius 2] [--refine-method gradient_lines]
//                  [--localisation]
//
// --score-scales adds a Key.Net row per coarse score map (keypoints.keynet.score_scale), timed
// right after the full-resolution one (load drifts), with --refine-radius. --localisation prints
// two more tables for each coarse setting, with refinement radius 0 and --refine-radius:
// the distance from each keypoint to the nearest local maximum of full-resolution Key.Net's score
// map on its level, and the repeatability under a known rotation and scaling of every third frame
// (keypoint_repeatability.h), beside full resolution, the whole pyramid downscaled (base_scale)
// and ORB.

#include <spdlog/spdlog.h>
#include <sys/resource.h>
#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <ctime>
#include <fstream>
#include <functional>
#include <sstream>

#include "dropd/core/resource_paths.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/perception/keynet_detector.h"
#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/keypoint_pyramid.h"
#include "dropd/perception/keypoint_refiner.h"
#include "dropd/perception/keypoint_repeatability.h"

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

// Distances to the local maxima of full-resolution Key.Net's score map are searched this far
// (level px); 5 in the table means none within it.
constexpr int kSearch = 4;

// Repeatability under a known warp of real frames (keypoint_repeatability.h): each frame is
// rotated by kWarpDegrees and scaled by kWarpScale about its centre, both images are detected,
// and each original keypoint mapped inside the warped image (kWarpBorder px from its edge)
// counts as repeated within 1 / 2 / 3 px; also the median distance of those within 2 px, the
// localisation noise. Every kStride-th frame.
constexpr double kWarpDegrees = 10.0;
constexpr double kWarpScale = 0.9;
constexpr int kWarpBorder = 16;
constexpr std::size_t kStride = 3;

void PrintRepeatability(const std::string& name, KeypointDetector& detector,
                        const std::vector<cv::Mat>& frames, int budget) {
  using dropd::perception::FractionAtMost;
  std::vector<double> distances;
  for (std::size_t f = 0; f < frames.size(); f += kStride) {
    const cv::Mat& gray = frames[f];
    const cv::Point2f centre(0.5f * static_cast<float>(gray.cols - 1),
                             0.5f * static_cast<float>(gray.rows - 1));
    const cv::Mat affine = cv::getRotationMatrix2D(centre, kWarpDegrees, kWarpScale);
    cv::Mat warped;
    cv::warpAffine(gray, warped, affine, gray.size(), cv::INTER_LINEAR);
    const std::vector<cv::KeyPoint> a = detector.Detect(gray, budget);
    const std::vector<double> d = dropd::perception::WarpedKeypointDistances(
        a, detector.Detect(warped, budget), affine, gray.size(), kWarpBorder);
    distances.insert(distances.end(), d.begin(), d.end());
  }
  std::vector<double> close;
  for (double d : distances) {
    if (d <= 2.0) close.push_back(d);
  }
  using namespace dropd::stats;
  std::printf("| %-34s | %5d | %5.3f | %5.3f | %5.3f | %5.2f |\n", name.c_str(), budget,
              FractionAtMost(distances, 1.0), FractionAtMost(distances, 2.0),
              FractionAtMost(distances, 3.0), Median(close));
  std::fflush(stdout);
}

// Keypoints of `coarse` against full-resolution Key.Net's local maxima over the clip: fraction
// within 0.5 / 1 / 2 / 3 level px of one, median and p90 distance.
void PrintLocalisation(const std::string& name, KeypointDetector& coarse,
                       const dropd::perception::KeyNetDetector& full,
                       const std::vector<cv::Mat>& frames, int budget) {
  using dropd::perception::FractionAtMost;
  const float floor = std::max(full.options().score_threshold,
                               full.model().FlatResponse() + full.options().min_score_above_flat);
  std::vector<double> all;
  for (const cv::Mat& gray : frames) {
    const std::vector<double> d = dropd::perception::DistancesToNearestMarked(
        coarse.Detect(gray, budget),
        dropd::perception::LocalMaximumMasks(full.ComputePyramid(gray).scores, floor), gray.size(),
        kSearch);
    all.insert(all.end(), d.begin(), d.end());
  }
  using namespace dropd::stats;
  std::printf("| %-34s | %5d | %5.3f | %5.3f | %5.3f | %5.3f | %5.2f | %5.2f |\n", name.c_str(),
              budget, FractionAtMost(all, 0.5), FractionAtMost(all, 1.0), FractionAtMost(all, 2.0),
              FractionAtMost(all, 3.0), Median(all), Percentile(all, 90));
  std::fflush(stdout);
}

// The Key.Net settings the --localisation tables compare.
struct CoarseSettings {
  int levels;
  double scale_factor;
  std::vector<double> score_scales;
  int refine_radius;
  std::string refine_method;
};

dropd::perception::KeypointOptions KeyNetOptions(const CoarseSettings& settings) {
  dropd::perception::KeypointOptions options;
  options.detector = "keynet";
  options.keynet.num_levels = settings.levels;
  options.keynet.scale_factor = settings.scale_factor;
  options.keynet.refinement.method = settings.refine_method;
  return options;
}

// Each coarse setting without and with refinement, by name, for `print`.
void ForEachCoarse(const CoarseSettings& settings,
                   const std::function<void(const std::string&, KeypointDetector&)>& print) {
  dropd::perception::KeypointOptions options = KeyNetOptions(settings);
  for (const double score_scale : settings.score_scales) {
    for (const int radius : {0, settings.refine_radius}) {
      options.keynet.score_scale = score_scale;
      options.keynet.refinement.search_radius_px = radius;
      auto coarse = dropd::perception::MakeKeypointDetector(options);
      char name[96];
      std::snprintf(name, sizeof(name), "score 1/%.2g, refine r %d", score_scale, radius);
      print(name, *coarse);
    }
  }
}

void LocalisationTable(const CoarseSettings& settings, const std::vector<cv::Mat>& frames,
                       int budget) {
  const dropd::perception::KeypointOptions options = KeyNetOptions(settings);
  const dropd::perception::KeyNetDetector full(options.keynet);
  dropd::perception::KeyNetDetector itself(options.keynet);  // a check of the measure: all 0
  PrintLocalisation("full resolution (itself)", itself, full, frames, budget);
  ForEachCoarse(settings, [&](const std::string& name, KeypointDetector& coarse) {
    PrintLocalisation(name, coarse, full, frames, budget);
  });
}

void RepeatabilityTable(const CoarseSettings& settings, const std::vector<cv::Mat>& frames,
                        int budget) {
  dropd::perception::KeypointOptions options = KeyNetOptions(settings);
  auto full = dropd::perception::MakeKeypointDetector(options);
  PrintRepeatability("full resolution", *full, frames, budget);
  ForEachCoarse(settings, [&](const std::string& name, KeypointDetector& coarse) {
    PrintRepeatability(name, coarse, frames, budget);
  });
  for (const double score_scale : settings.score_scales) {  // the whole pyramid downscaled instead
    options.keynet.base_scale = score_scale;
    auto downscaled = dropd::perception::MakeKeypointDetector(options);
    char name[96];
    std::snprintf(name, sizeof(name), "base_scale %.2g (coarse keypoints)", score_scale);
    PrintRepeatability(name, *downscaled, frames, budget);
  }
  options.detector = "orb";
  auto orb = dropd::perception::MakeKeypointDetector(options);
  PrintRepeatability("orb", *orb, frames, budget);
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
  std::vector<double> score_scales;
  int refine_radius = 2;  // the refined variant, compared with radius 0 (the default: no search)
  bool localisation = false;
  std::string refine_method = dropd::perception::KeypointRefiner::Options{}.method;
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
  app.add_option("--score-scales", score_scales,
                 "also time Key.Net with these coarse score maps (keypoints.keynet.score_scale)")
      ->delimiter(',');
  app.add_option("--refine-radius", refine_radius, "keypoints.keynet.refine_radius_px");
  app.add_option("--refine-method", refine_method, "shi_tomasi | gradient_lines");
  app.add_flag("--localisation", localisation,
               "compare coarse-score keypoints with full-resolution Key.Net's");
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
    for (const double score_scale : score_scales) {
      options.keynet.score_scale = score_scale;
      options.keynet.refinement.search_radius_px = refine_radius;
      auto coarse = dropd::perception::MakeKeypointDetector(options);
      char coarse_name[96];
      std::snprintf(coarse_name, sizeof(coarse_name), "keynet score 1/%.2g, refine r %d",
                    score_scale, refine_radius);
      PrintRow(coarse_name, budget, Run(*coarse, frames, budget, repeat));
      options.keynet.score_scale = 1.0;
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
  if (localisation) {
    const CoarseSettings settings{levels, scale_factor, score_scales, refine_radius, refine_method};
    std::printf(
        "\nDistance from each keypoint to the nearest local maximum of full-resolution Key.Net's "
        "score map on its level (level px; 5 = none within 4 px)\n\n| setting | budget | <= 0.5 | "
        "<= 1 | <= 2 | <= 3 | median | p90 |\n|---|---|---|---|---|---|---|---|\n");
    for (const int budget : budgets) LocalisationTable(settings, frames, budget);
    std::printf(
        "\nRepeatability, each %zu-th frame rotated %.0f deg and scaled %.2f: fraction of mapped "
        "keypoints with one within 1 / 2 / 3 px, median distance of those within 2 px\n\n| "
        "setting | budget | <= 1 | <= 2 | <= 3 | median |\n|---|---|---|---|---|---|\n",
        kStride, kWarpDegrees, kWarpScale);
    for (const int budget : budgets) RepeatabilityTable(settings, frames, budget);
  }
  std::printf("\npeak RSS %.0f MB\n", PeakRssMb());
  return 0;
}
