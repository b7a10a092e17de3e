// What running YOLOv8n-seg at a smaller input costs and saves: for each model (the shared 640x640
// ONNX and copies written by scripts/resize_yolo_onnx.py) the latency on the fr1/xyz clip and on
// vtest.avi, and the detections on messi5.jpg and vtest.avi compared with the first model, taken
// as the reference (person recall at box IoU >= 0.5, mean mask IoU of matched people).
// Results: docs/benchmarks.md ("YOLO input size").

#include <CLI/CLI.hpp>
#include <opencv2/imgcodecs.hpp>
#include <opencv2/videoio.hpp>

#include <memory>

#include "dropd/core/logging.h"
#include "dropd/core/resource_paths.h"
#include "dropd/core/stopwatch.h"
#include "dropd/perception/non_max_suppression.h"
#include "dropd/perception/yolo_segmenter.h"
#include "perception_bench_util.h"

namespace {

namespace perception = dropd::perception;
using Instances = std::vector<perception::Instance>;

constexpr int kPerson = 0;
constexpr int kSportsBall = 32;
constexpr float kMatchIou = 0.5f;

Instances People(const Instances& all) {
  Instances people;
  for (const auto& i : all) {
    if (i.class_id == kPerson) people.push_back(i);
  }
  return people;
}

float BestScore(const Instances& all, int class_id) {
  float best = 0.0f;
  for (const auto& i : all) {
    if (i.class_id == class_id) best = std::max(best, i.score);
  }
  return best;
}

double MaskIou(const cv::Mat& a, const cv::Mat& b) {
  const double inter = cv::countNonZero(a & b);
  const double uni = cv::countNonZero(a | b);
  return uni > 0 ? inter / uni : 0.0;
}

struct Comparison {
  int reference = 0;
  int matched = 0;
  int detected = 0;
  double mask_iou_sum = 0.0;
};

void Compare(const Instances& reference, const Instances& got, Comparison* c) {
  const Instances ref = People(reference);
  const Instances det = People(got);
  c->reference += static_cast<int>(ref.size());
  c->detected += static_cast<int>(det.size());
  std::vector<bool> used(det.size(), false);
  for (const auto& r : ref) {
    int best = -1;
    float best_iou = kMatchIou;
    for (std::size_t j = 0; j < det.size(); ++j) {
      const float iou =
          perception::IntersectionOverUnion(cv::Rect2f(r.box), cv::Rect2f(det[j].box));
      if (!used[j] && iou >= best_iou) {
        best = static_cast<int>(j);
        best_iou = iou;
      }
    }
    if (best < 0) continue;
    used[best] = true;
    ++c->matched;
    c->mask_iou_sum += MaskIou(r.mask, det[best].mask);
  }
}

std::vector<cv::Mat> VtestFrames(const std::string& path, int step) {
  std::vector<cv::Mat> frames;
  cv::VideoCapture video(path);
  cv::Mat frame;
  for (int i = 0; video.read(frame); ++i) {
    if (i % step == 0) frames.push_back(frame.clone());
  }
  return frames;
}

dropd::io::InputFrame Frame(const cv::Mat& image) {
  dropd::io::InputFrame frame;
  frame.image = image;
  return frame;
}

std::vector<double> Time(perception::YoloSegmenter& yolo, const std::vector<cv::Mat>& images,
                         std::vector<Instances>* results) {
  yolo.Segment(Frame(images.front()));  // warm-up
  std::vector<double> ms;
  for (const auto& image : images) {
    dropd::Stopwatch watch;
    Instances out = yolo.Segment(Frame(image));
    ms.push_back(watch.ElapsedMs());
    if (results) results->push_back(std::move(out));
  }
  return ms;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"YOLO-seg latency and detections at several input sizes"};
  std::vector<std::string> models;
  std::string clip;
  std::string samples = "/usr/share/doc/opencv-doc/examples/data";
  int vtest_step = 20;
  int threads = 0;
  app.add_option("models", models, "ONNX models; the first is the accuracy reference")->required();
  app.add_option("--clip", clip, "TUM folder (default $DROPD_DATA/rgbd_dataset_freiburg1_xyz)");
  app.add_option("--samples", samples, "folder with messi5.jpg and vtest.avi");
  app.add_option("--vtest-step", vtest_step, "use every N-th vtest frame");
  app.add_option("--threads", threads, "cv::setNumThreads (0 = default)");
  CLI11_PARSE(app, argc, argv);
  dropd::SetupLogging(dropd::LogLevel::kQuiet);
  if (clip.empty() && dropd::DataRoot())
    clip = (*dropd::DataRoot() / dropd::kTumFr1XyzClip).string();
  if (threads > 0) cv::setNumThreads(threads);
  const auto tum = dropd::bench::LoadTumImages(clip);
  const auto vtest = VtestFrames(samples + "/vtest.avi", vtest_step);
  const cv::Mat messi = cv::imread(samples + "/messi5.jpg");
  if (tum.empty() || vtest.empty() || messi.empty()) {
    std::fprintf(stderr, "missing inputs: clip '%s' or samples '%s'\n", clip.c_str(),
                 samples.c_str());
    return 2;
  }
  std::printf("OpenCV threads %d; fr1/xyz %zu frames, vtest %zu frames (every %d-th)\n",
              cv::getNumThreads(), tum.size(), vtest.size(), vtest_step);
  std::vector<Instances> reference;
  for (std::size_t m = 0; m < models.size(); ++m) {
    perception::YoloSegmenterOptions options;
    options.model_path = models[m];
    std::unique_ptr<perception::YoloSegmenter> yolo;
    try {
      yolo = std::make_unique<perception::YoloSegmenter>(options);
    } catch (const std::exception& e) {
      std::fprintf(stderr, "%s: %s\n", models[m].c_str(), e.what());
      return 2;
    }
    const cv::Size size = yolo->layout().network_size;
    const auto tum_t = dropd::bench::Summarize(Time(*yolo, tum, nullptr));
    std::vector<Instances> vtest_out;
    const auto vtest_t = dropd::bench::Summarize(Time(*yolo, vtest, &vtest_out));
    const Instances messi_out = yolo->Segment(Frame(messi));
    if (m == 0) reference = vtest_out;
    Comparison c;
    for (std::size_t i = 0; i < vtest_out.size(); ++i) Compare(reference[i], vtest_out[i], &c);
    std::printf(
        "%dx%d (%s)\n  latency fr1/xyz median %.1f p90 %.1f min %.1f ms | vtest median "
        "%.1f p90 %.1f min %.1f ms | peak RSS %.0f MiB\n",
        size.width, size.height, models[m].c_str(), tum_t.median_ms, tum_t.p90_ms, tum_t.min_ms,
        vtest_t.median_ms, vtest_t.p90_ms, vtest_t.min_ms, dropd::bench::PeakRssMiB());
    std::printf(
        "  messi5: person %.2f, sports ball %.2f | vtest: %d people (reference %d), "
        "recall vs reference %.3f, mean mask IoU %.3f\n",
        BestScore(messi_out, kPerson), BestScore(messi_out, kSportsBall), c.detected, c.reference,
        c.reference ? double(c.matched) / c.reference : 0.0,
        c.matched ? c.mask_iou_sum / c.matched : 0.0);
  }
  return 0;
}
