// Latency and memory of the perception modules (depth, segmentation) on the fr1/xyz clip:
// median / p90 per frame after one warm-up frame, and the process's peak RSS. Run one module per
// process for clean memory numbers (peak RSS is process-wide). Commands and results:
// docs/benchmarks.md ("Perception modules").

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>
#include <opencv2/core.hpp>
#include <opencv2/features2d.hpp>
#include <opencv2/imgproc.hpp>

#include <functional>
#include <future>
#include <memory>

#include "dropd/core/logging.h"
#include "dropd/core/resource_paths.h"
#include "dropd/core/stopwatch.h"
#include "dropd/perception/network_depth_estimator.h"
#include "dropd/perception/selfie_segmenter.h"
#include "dropd/perception/yolo_segmenter.h"
#include "perception_bench_util.h"

namespace {

using dropd::Stopwatch;
using dropd::bench::PrintRow;
using dropd::bench::Summarize;
namespace perception = dropd::perception;

struct Args {
  std::string module = "fastdepth";
  std::string clip;
  std::string models;
  std::string yolo_model;
  std::vector<int> yolo_size = {0, 0};  // W H; 0 0 = the model's (else rewritten in memory)
  std::string vit_model;
  std::vector<int> vit_size = {518, 518};  // H W
  int threads = 0;
  int repeat = 1;
  int max_frames = 0;
  bool no_simplify = false;  // load the ONNX graphs as they are (BackendOptions::simplify_graph)
};

dropd::io::InputFrame Frame(const cv::Mat& image, std::size_t index) {
  dropd::io::InputFrame frame;
  frame.image = image;
  frame.index = index;
  return frame;
}

// Runs `step` on every image `repeat` times after one warm-up call; summarises per-call wall
// times and the process CPU time per call.
dropd::bench::TimingSummary TimeFrames(
    const std::vector<cv::Mat>& images, int repeat,
    const std::function<void(const cv::Mat&, std::size_t)>& step) {
  step(images.front(), 0);  // warm-up: first-run allocations and graph optimisation
  std::vector<double> ms;
  const double cpu_start = dropd::bench::ProcessCpuMs();
  for (int r = 0; r < repeat; ++r) {
    for (std::size_t i = 0; i < images.size(); ++i) {
      Stopwatch watch;
      step(images[i], i);
      ms.push_back(watch.ElapsedMs());
    }
  }
  dropd::bench::TimingSummary summary = Summarize(ms);
  summary.cpu_ms_per_frame = (dropd::bench::ProcessCpuMs() - cpu_start) / ms.size();
  return summary;
}

std::unique_ptr<perception::DepthEstimator> MakeDepth(const Args& args, const std::string& kind) {
  if (kind == "fastdepth") {
    perception::NetworkDepthEstimator::Options options = perception::FastDepthOptions(args.models);
    options.backend.simplify_graph = !args.no_simplify;
    return std::make_unique<perception::NetworkDepthEstimator>(options);
  }
  auto options = perception::DepthAnythingV2MetricOptions(args.vit_model);
  options.backend.num_threads = args.threads;
  options.resize_mode = "fixed";
  options.input_height = args.vit_size.at(0);
  options.input_width = args.vit_size.at(1);
  options.range.d_max = 20.0f;  // random weights span sigmoid * 20 m
  return std::make_unique<perception::NetworkDepthEstimator>(options);
}

std::unique_ptr<perception::InstanceSegmenter> MakeSegmenter(const Args& args,
                                                             const std::string& kind) {
  if (kind == "selfie") {
    perception::SelfieSegmenterOptions options;
    options.model_path = args.models + "/" + dropd::kSelfieModel;
    options.backend.simplify_graph = !args.no_simplify;
    return std::make_unique<perception::SelfieSegmenter>(options);
  }
  perception::YoloSegmenterOptions options;
  options.model_path =
      args.yolo_model.empty() ? args.models + "/" + dropd::kYoloSegModel : args.yolo_model;
  options.input_width = args.yolo_size.at(0);
  options.input_height = args.yolo_size.at(1);
  options.backend.simplify_graph = !args.no_simplify;
  return std::make_unique<perception::YoloSegmenter>(options);
}

void BenchSingle(const Args& args, const std::vector<cv::Mat>& images) {
  Stopwatch load;
  const bool is_depth = args.module == "fastdepth" || args.module == "vit";
  std::unique_ptr<perception::DepthEstimator> depth;
  std::unique_ptr<perception::InstanceSegmenter> segmenter;
  if (is_depth) {
    depth = MakeDepth(args, args.module);
  } else {
    segmenter = MakeSegmenter(args, args.module);
  }
  const double load_ms = load.ElapsedMs();
  std::size_t detections = 0;
  const auto timing = TimeFrames(images, args.repeat, [&](const cv::Mat& image, std::size_t i) {
    if (depth) {
      depth->Estimate(Frame(image, i));
    } else {
      detections += segmenter->Segment(Frame(image, i)).size();
    }
  });
  std::string name = args.module;
  if (args.module == "vit") {
    name += " " + std::to_string(args.vit_size[0]) + "x" + std::to_string(args.vit_size[1]);
  }
  if (args.module == "yolo" && !args.yolo_model.empty()) name += " (" + args.yolo_model + ")";
  if (args.module == "yolo" && args.yolo_size[0] > 0) {
    name += " " + std::to_string(args.yolo_size[0]) + "x" + std::to_string(args.yolo_size[1]);
  }
  PrintRow(name, timing, load_ms);
  if (!depth) std::printf("  instances per frame: %.2f\n", detections / double(timing.samples + 1));
}

// Depth, segmentation and a keypoint stand-in (OpenCV ORB, 1000 points: the Key.Net detector has
// its own benchmark) launched together per frame, as the front end does.
void BenchParallel(const Args& args, const std::vector<cv::Mat>& images) {
  auto depth = MakeDepth(args, "fastdepth");
  auto segmenter = MakeSegmenter(args, "yolo");
  auto orb = cv::ORB::create(1000);
  std::vector<double> depth_ms, seg_ms, kp_ms;
  const auto timing = TimeFrames(images, args.repeat, [&](const cv::Mat& image, std::size_t i) {
    auto timed = [](const std::function<void()>& f, std::vector<double>* out) {
      Stopwatch w;
      f();
      out->push_back(w.ElapsedMs());
    };
    auto d = std::async(std::launch::async,
                        [&] { timed([&] { depth->Estimate(Frame(image, i)); }, &depth_ms); });
    auto s = std::async(std::launch::async,
                        [&] { timed([&] { segmenter->Segment(Frame(image, i)); }, &seg_ms); });
    timed(
        [&] {
          cv::Mat gray;
          cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
          std::vector<cv::KeyPoint> keypoints;
          orb->detect(gray, keypoints);
        },
        &kp_ms);
    d.get();
    s.get();
  });
  const std::string yolo = args.yolo_model.empty() ? "yolo640" : args.yolo_model;
  PrintRow("parallel frame (fastdepth+" + yolo + "+orb)", timing, 0.0);
  PrintRow("  fastdepth inside parallel", Summarize(depth_ms), 0.0);
  PrintRow("  yolo inside parallel", Summarize(seg_ms), 0.0);
  PrintRow("  orb inside parallel", Summarize(kp_ms), 0.0);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Perception module latency on a TUM clip (median/p90 ms, peak RSS)"};
  Args args;
  app.add_option("--module", args.module, "fastdepth | vit | yolo | selfie | parallel")
      ->check(CLI::IsMember({"fastdepth", "vit", "yolo", "selfie", "parallel"}));
  app.add_option("--clip", args.clip,
                 "TUM folder (default $DROPD_DATA/rgbd_dataset_freiburg1_xyz)");
  app.add_option("--models", args.models, "models root (default $DROPD_MODELS)");
  app.add_option("--yolo-model", args.yolo_model, "YOLO-seg ONNX (e.g. a resized copy)");
  app.add_option("--yolo-size", args.yolo_size,
                 "YOLO network input W H (the shipped ONNX is rewritten in memory)")
      ->expected(2);
  app.add_option("--vit-model", args.vit_model, "TorchScript from export_vit_dpt_random.py");
  app.add_option("--vit-size", args.vit_size, "network input H W")->expected(2);
  app.add_option("--threads", args.threads, "cv::setNumThreads / torch threads (0 = default)");
  app.add_option("--repeat", args.repeat, "passes over the clip");
  app.add_option("--max-frames", args.max_frames, "use only the first N frames (0 = all)");
  app.add_flag("--no-simplify", args.no_simplify,
               "load the ONNX graphs as shipped (no in-memory graph simplification)");
  CLI11_PARSE(app, argc, argv);
  dropd::SetupLogging(dropd::LogLevel::kQuiet);
  if (args.clip.empty() && dropd::DataRoot()) {
    args.clip = (*dropd::DataRoot() / dropd::kTumFr1XyzClip).string();
  }
  if (args.models.empty() && dropd::ModelsRoot()) args.models = dropd::ModelsRoot()->string();
  auto images = dropd::bench::LoadTumImages(args.clip);
  if (args.max_frames > 0 && static_cast<int>(images.size()) > args.max_frames) {
    images.resize(args.max_frames);
  }
  if (images.empty()) {
    std::fprintf(stderr, "no images under '%s' (set --clip or DROPD_DATA)\n", args.clip.c_str());
    return 2;
  }
  if (args.threads > 0) cv::setNumThreads(args.threads);
  std::printf("clip %s: %zu frames %dx%d, OpenCV threads %d\n", args.clip.c_str(), images.size(),
              images[0].cols, images[0].rows, cv::getNumThreads());
  try {
    if (args.module == "parallel") {
      BenchParallel(args, images);
    } else {
      BenchSingle(args, images);
    }
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  }
  return 0;
}
