// `dropd inspect`: runs the front end on one image (or one frame of a dataset) and writes what it
// saw as pictures a person can check, plus a JSON summary:
//   keypoints.png      kept keypoints over the image (colour = level), dynamic ones as red crosses
//   keynet_vs_orb.png  Key.Net and ORB at the same budget, cells without keypoints shaded,
//                      with their coverage (fraction of 32 px cells holding a keypoint)
//   depth.png          the depth map in false colour with a scale bar in metres
//   mask.png           the dilated dynamic mask over the image (when a segmenter runs)
//   summary.json       counts, coverage, per-module timings, depth range

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dropd/app/cli_checks.h"
#include "dropd/app/commands.h"
#include "dropd/core/camera_presets.h"
#include "dropd/core/errors.h"
#include "dropd/core/option_limits.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/frontend/feature_visualization.h"
#include "dropd/frontend/frontend.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/perception/keypoint_coverage.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/perception_factory.h"

namespace dropd::app {
namespace {

struct InspectArgs {
  std::string image;
  std::string dataset;
  std::size_t frame = 0;
  std::string out;
  std::string depth = "fastdepth";
  std::string masks = "yolo";
  std::string camera;  // preset name; default: the dataset's calibration
  int features = 1000;
  int threads = 2;
};

struct Input {
  io::InputFrame frame;
  PinholeCamera camera;
  std::string camera_source;
};

Input LoadInput(const InspectArgs& args) {
  Input input;
  std::optional<PinholeCamera> camera;
  if (!args.dataset.empty()) {
    auto reader = io::OpenSequence(args.dataset);
    if (!reader->Seek(args.frame)) {
      throw InputError(args.dataset, "frame " + std::to_string(args.frame) + " is out of range");
    }
    auto frame = reader->Next();
    if (!frame) throw InputError(args.dataset, "no frame " + std::to_string(args.frame));
    input.frame = std::move(*frame);
    camera = reader->Camera();
    input.camera_source = "dataset " + reader->Name();
  } else {
    input.frame.image = cv::imread(args.image, cv::IMREAD_COLOR);
    input.frame.image_path = args.image;
    if (input.frame.image.empty()) throw InputError(args.image, "cannot read the image");
  }
  if (!input.frame.ok()) throw InputError(input.frame.image_path, input.frame.error);
  const cv::Size size = input.frame.image.size();
  if (!args.camera.empty()) {
    camera = CameraPreset(args.camera)
                 .Scaled(static_cast<double>(size.width) / CameraPreset(args.camera).width());
    input.camera_source = "preset " + args.camera;
  }
  if (!camera) {
    // Pictures and counts do not depend on the intrinsics; only the 3D points would.
    camera = PinholeCamera(size.width, size.height, size.width, size.width, (size.width - 1) / 2.0,
                           (size.height - 1) / 2.0);
    input.camera_source = "assumed pinhole (f = image width): 3D points are approximate";
    spdlog::warn("inspect: no calibration given (--camera); {}", input.camera_source);
  }
  input.camera = *camera;
  return input;
}

struct Detection {
  std::vector<cv::KeyPoint> keypoints;
  double detect_ms = 0.0;
  double describe_ms = 0.0;
  double coverage = 0.0;
};

Detection Detect(perception::KeypointDetector& detector, const cv::Mat& gray, int budget) {
  Detection d;
  const Stopwatch watch;
  d.keypoints = detector.Detect(gray, budget);
  d.detect_ms = watch.ElapsedMs();
  const Stopwatch describe;
  perception::OrbDescriptorExtractor().Compute(gray, &d.keypoints);
  d.describe_ms = describe.ElapsedMs();
  d.coverage = perception::KeypointCoverage(d.keypoints, gray.size());
  return d;
}

nlohmann::json DepthSummary(const cv::Mat& depth) {
  std::vector<double> valid;
  for (int v = 0; v < depth.rows; ++v) {
    const float* row = depth.ptr<float>(v);
    for (int u = 0; u < depth.cols; ++u) {
      if (row[u] > 0.0f && std::isfinite(row[u])) valid.push_back(row[u]);
    }
  }
  nlohmann::json j;
  j["valid_fraction"] =
      depth.empty() ? 0.0 : static_cast<double>(valid.size()) / static_cast<double>(depth.total());
  if (!valid.empty()) {
    j["min_m"] = stats::Min(valid);
    j["p01_m"] = stats::Percentile(valid, 1.0);
    j["median_m"] = stats::Median(valid);
    j["p99_m"] = stats::Percentile(valid, 99.0);
    j["max_m"] = stats::Max(valid);
  }
  return j;
}

void WritePng(const std::filesystem::path& path, const cv::Mat& image) {
  if (!cv::imwrite(path.string(), image)) throw InputError(path.string(), "cannot write the image");
  spdlog::info("inspect: wrote {}", path.string());
}

std::string Title(const std::string& name, const Detection& d) {
  return name + ": " + std::to_string(d.keypoints.size()) + " keypoints, coverage " +
         std::to_string(static_cast<int>(std::lround(100.0 * d.coverage))) + "% of 32 px cells, " +
         std::to_string(static_cast<int>(std::lround(d.detect_ms))) + " ms";
}

frontend::FeatureFrame RunFrontend(const InspectArgs& args, const Input& input, bool* segmented) {
  perception::DepthEstimatorOptions depth_options;
  depth_options.model = args.depth;
  perception::SegmenterOptions seg_options;
  seg_options.model = args.masks;
  perception::KeypointOptions keypoints;
  keypoints.budget = args.features;
  frontend::Frontend::Options options;
  options.num_threads = args.threads;
  options.feature_budget = args.features;
  frontend::Frontend frontend(input.camera, perception::MakeDepthEstimator(depth_options),
                              perception::MakeKeypointDetector(keypoints),
                              perception::MakeSegmenter(seg_options),
                              perception::DynamicMaskFilterOptions{}, options);
  *segmented = frontend.has_segmenter();
  frontend::FeatureFrame features = frontend.Process(input.frame);
  if (!features.ok()) throw InputError(input.frame.image_path, features.error);
  return features;
}

// Key.Net detections that fall on the dynamic mask, to draw as removed.
std::vector<cv::KeyPoint> OnMask(const std::vector<cv::KeyPoint>& keypoints, const cv::Mat& mask) {
  std::vector<cv::KeyPoint> removed;
  if (mask.empty()) return removed;
  for (const cv::KeyPoint& kp : keypoints) {
    const cv::Point p(cvRound(kp.pt.x), cvRound(kp.pt.y));
    if (cv::Rect(0, 0, mask.cols, mask.rows).contains(p) && mask.at<uchar>(p) != 0) {
      removed.push_back(kp);
    }
  }
  return removed;
}

void WritePictures(const std::filesystem::path& out_dir, const InspectArgs& args,
                   const cv::Mat& image, const frontend::FeatureFrame& features, const Detection& k,
                   const Detection& o, const nlohmann::json& depth, bool segmented) {
  WritePng(out_dir / "keypoints.png",
           frontend::DrawKeypoints(
               image, features.keypoints,
               std::to_string(features.size()) + " static keypoints (" +
                   std::to_string(features.num_removed_dynamic) + " dynamic removed, " +
                   std::to_string(features.num_without_depth) + " without depth)",
               OnMask(k.keypoints, features.dynamic_mask)));
  const int cell = perception::kCoverageCellPx;
  WritePng(out_dir / "keynet_vs_orb.png",
           frontend::SideBySide(
               {frontend::DrawKeypoints(frontend::ShadeEmptyCells(image, k.keypoints, cell),
                                        k.keypoints, Title("Key.Net", k)),
                frontend::DrawKeypoints(frontend::ShadeEmptyCells(image, o.keypoints, cell),
                                        o.keypoints, Title("ORB", o))}));
  if (depth.contains("p99_m")) {
    WritePng(
        out_dir / "depth.png",
        frontend::ColorizeDepth(features.depth_map, depth["p01_m"].get<double>(),
                                depth["p99_m"].get<double>(), "depth: " + features.depth_source));
  }
  if (segmented) {
    WritePng(out_dir / "mask.png",
             frontend::OverlayMask(image, features.dynamic_mask,
                                   "dilated dynamic mask (" + args.masks + ")"));
  }
}

nlohmann::json Summary(const InspectArgs& args, const Input& input,
                       const frontend::FeatureFrame& features, const Detection& k,
                       const Detection& o, const nlohmann::json& depth) {
  nlohmann::json summary;
  summary["input"] =
      args.dataset.empty() ? args.image : args.dataset + " frame " + std::to_string(args.frame);
  summary["camera"] = input.camera_source;
  summary["modules"] = {
      {"depth", features.depth_source}, {"keypoints", "keynet"}, {"segmentation", args.masks}};
  summary["budget"] = args.features;
  summary["counts"] = {{"detected", features.num_detected},
                       {"removed_dynamic", features.num_removed_dynamic},
                       {"kept", features.size()},
                       {"without_depth", features.num_without_depth}};
  summary["coverage_32px"] = {{"keynet", k.coverage}, {"orb", o.coverage}};
  summary["timings_ms"] = features.timings_ms;
  summary["comparison_ms"] = {{"keynet_detect", k.detect_ms},
                              {"keynet_describe", k.describe_ms},
                              {"orb_detect", o.detect_ms},
                              {"orb_describe", o.describe_ms}};
  summary["depth"] = depth;
  return summary;
}

int RunInspect(const InspectArgs& args) {
  if (args.image.empty() == args.dataset.empty()) {
    throw ConfigError("inspect", "give exactly one of --image and --dataset");
  }
  const Input input = LoadInput(args);
  const std::filesystem::path out_dir(args.out);
  std::filesystem::create_directories(out_dir);
  bool segmented = false;
  const frontend::FeatureFrame features = RunFrontend(args, input, &segmented);

  // Both detectors again, unmasked, for the side-by-side comparison at the same budget.
  perception::KeypointOptions keypoints;
  keypoints.budget = args.features;
  auto keynet = perception::MakeKeypointDetector(keypoints);
  keypoints.detector = "orb";
  auto orb = perception::MakeKeypointDetector(keypoints);
  const Detection k = Detect(*keynet, features.gray, args.features);
  const Detection o = Detect(*orb, features.gray, args.features);

  const nlohmann::json depth = DepthSummary(features.depth_map);
  WritePictures(out_dir, args, input.frame.image, features, k, o, depth, segmented);
  std::ofstream(out_dir / "summary.json")
      << Summary(args, input, features, k, o, depth).dump(2) << "\n";
  spdlog::info("inspect: {} keypoints kept, coverage Key.Net {:.3f} vs ORB {:.3f}; summary in {}",
               features.size(), k.coverage, o.coverage, (out_dir / "summary.json").string());
  return 0;
}

}  // namespace

void AddInspectCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<InspectArgs>();
  auto* cmd = app.add_subcommand(
      "inspect", "Run the front end on one frame; write pictures and a JSON summary");
  auto* image = cmd->add_option("--image", args->image, "An image file");
  auto* dataset = cmd->add_option("--dataset", args->dataset,
                                  "A dataset folder (TUM layout, image folder, video)");
  image->excludes(dataset);
  // Validated as text: a std::size_t would take "-1" as 18446744073709551615.
  cmd->add_option("--frame", args->frame, "Frame index in the dataset")
      ->needs(dataset)
      ->check(NonNegativeInteger());
  cmd->add_option("--out", args->out, "Output folder")->required();
  cmd->add_option("--depth", args->depth, "fastdepth | sensor | a depth model file");
  cmd->add_option("--masks", args->masks, "yolo | selfie | none");
  cmd->add_option("--camera", args->camera, "Camera preset (tum_fr1, ...) when the input has none");
  cmd->add_option("--features", args->features, "Keypoint budget")
      ->check(CLI::Range(1, kMaxFeatureBudget));
  cmd->add_option("--threads", args->threads, "Front-end threads (0 = sequential)")
      ->check(CLI::Range(0, kMaxThreads));
  cmd->callback([runner, args] { *runner = [args] { return RunInspect(*args); }; });
}

}  // namespace dropd::app
