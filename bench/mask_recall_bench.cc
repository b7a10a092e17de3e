// mask_recall_bench: how much of the people the front end's dynamic masks cover, per
// configuration, on a synthetic sequence whose rendered instance masks are the truth. It runs the
// real front end (the configuration's segmenter, keypoint detector, segmentation_every, carried
// mask growth, async segmentation) frame by frame and compares each frame's mask, the one its
// keypoints were filtered with, to the rendered people. This is what issue 13 asks of the
// shortcuts that skip the segmenter on some frames: person recall not below the 320x256 copy
// segmenting every frame. Markdown to stdout (recorded in docs/benchmarks.md).
//
//   mask_recall_bench --dataset SIM_SEQ --configs a.yaml,b.yaml [--max-frames N]
//                     [--min-person-px 400] [--caught-share 0.5]
//
// Depth is read from the sequence (sensor): it does not change the masks. The front end runs
// sequentially (deterministic; async segmentation adopts frame k's mask on frame k + 1).

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <map>
#include <stdexcept>
#include <string>
#include <vector>

#include "dropd/frontend/frontend.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/perception/keypoint_factory.h"
#include "dropd/perception/perception_factory.h"
#include "dropd/system/run_config.h"

namespace {

constexpr int kPersonClass = 0;  // COCO

struct Args {
  std::string dataset;
  std::vector<std::string> configs;
  int max_frames = 0;
  int min_person_px = 400;    // a rendered person smaller than this is not counted (border slivers)
  double caught_share = 0.5;  // a person is caught when this share of its pixels is masked
};

struct Tally {
  double person_px = 0.0;
  double covered_px = 0.0;
  double masked_px = 0.0;
  double image_px = 0.0;
  int people = 0;
  int caught = 0;
  int frames = 0;
  int frames_with_people = 0;
  int leaked_keypoints = 0;  // kept keypoints on a rendered person
};

// Adds one frame: each rendered person's pixels and how many of them the mask covers, the masked
// area, and the kept keypoints that lie on a person.
void CountFrame(const Args& args, const dropd::io::InputFrame& frame,
                const dropd::frontend::FeatureFrame& out, Tally* t) {
  const cv::Mat& ids = frame.instance_mask;
  const cv::Mat& mask = out.dynamic_mask;
  std::map<int, std::pair<int, int>> per_instance;  // id -> (pixels, covered)
  cv::Mat person(ids.size(), CV_8UC1, cv::Scalar(0));
  for (int v = 0; v < ids.rows; ++v) {
    for (int u = 0; u < ids.cols; ++u) {
      const int id = ids.at<uint16_t>(v, u);
      if (id == 0) continue;
      const auto cls = frame.instance_classes.find(id);
      if (cls == frame.instance_classes.end() || cls->second != kPersonClass) continue;
      person.at<uint8_t>(v, u) = 255;
      auto& [pixels, covered] = per_instance[id];
      ++pixels;
      if (!mask.empty() && mask.at<uint8_t>(v, u) != 0) ++covered;
    }
  }
  bool any = false;
  for (const auto& [id, pc] : per_instance) {
    t->person_px += pc.first;
    t->covered_px += pc.second;
    if (pc.first < args.min_person_px) continue;
    any = true;
    ++t->people;
    if (pc.second >= args.caught_share * pc.first) ++t->caught;
  }
  t->frames_with_people += any ? 1 : 0;
  ++t->frames;
  t->image_px += static_cast<double>(ids.total());
  if (!mask.empty()) t->masked_px += cv::countNonZero(mask);
  for (const cv::KeyPoint& kp : out.keypoints) {
    const int u = cvRound(kp.pt.x);
    const int v = cvRound(kp.pt.y);
    if (u >= 0 && v >= 0 && u < person.cols && v < person.rows && person.at<uint8_t>(v, u) != 0) {
      ++t->leaked_keypoints;
    }
  }
}

Tally RunOne(const Args& args, const std::string& config_path) {
  const dropd::RunConfig config = dropd::LoadRunConfig(config_path);
  dropd::io::SequenceOptions sequence = config.sequence;
  sequence.tum.load_masks = true;
  auto reader = dropd::io::OpenSequence(args.dataset, sequence);
  const auto camera = reader->Camera();
  if (!camera) throw std::runtime_error(args.dataset + ": no calibration");
  dropd::perception::DepthEstimatorOptions depth = config.depth;
  depth.model = "sensor";
  dropd::frontend::Frontend::Options options = config.frontend;
  options.num_threads = 0;
  options.feature_budget = config.keypoints.budget;
  options.descriptor = config.keypoints.descriptor;
  dropd::frontend::Frontend frontend(*camera, dropd::perception::MakeDepthEstimator(depth),
                                     dropd::perception::MakeKeypointDetector(config.keypoints),
                                     dropd::perception::MakeSegmenter(config.segmentation),
                                     config.masking, options);
  Tally tally;
  while (auto frame = reader->Next()) {
    if (args.max_frames > 0 && tally.frames >= args.max_frames) break;
    if (!frame->ok() || frame->instance_mask.empty()) continue;
    CountFrame(args, *frame, frontend.Process(*frame), &tally);
  }
  return tally;
}

void PrintRow(const std::string& config, const Tally& t) {
  const auto share = [](double a, double b) { return b > 0.0 ? a / b : 0.0; };
  std::printf("| %s | %d | %.3f | %d / %d = %.3f | %.3f | %d (%.2f per frame with people) |\n",
              config.c_str(), t.frames, share(t.covered_px, t.person_px), t.caught, t.people,
              share(t.caught, t.people), share(t.masked_px, t.image_px), t.leaked_keypoints,
              share(t.leaked_keypoints, t.frames_with_people));
  std::fflush(stdout);
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Person recall of the front end's dynamic masks against rendered instance masks"};
  Args args;
  app.add_option("--dataset", args.dataset, "dropd sim sequence (with mask.txt)")->required();
  app.add_option("--configs", args.configs, "YAML configs (dropd run --config)")
      ->delimiter(',')
      ->required();
  app.add_option("--max-frames", args.max_frames, "frames per configuration (0 = all)");
  app.add_option("--min-person-px", args.min_person_px, "smallest rendered person counted");
  app.add_option("--caught-share", args.caught_share, "masked share that catches a person");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  std::printf(
      "dataset %s; a person is caught when >= %.0f %% of its pixels are masked (people "
      ">= %d px)\n\n",
      args.dataset.c_str(), 100.0 * args.caught_share, args.min_person_px);
  std::printf(
      "| config | frames | person pixels masked | people caught | image masked | kept keypoints "
      "on people |\n|---|---|---|---|---|---|\n");
  try {
    for (const std::string& config : args.configs) PrintRow(config, RunOne(args, config));
  } catch (const std::exception& e) {
    std::fprintf(stderr, "mask_recall_bench: %s\n", e.what());
    return 1;
  }
  return 0;
}
