// `dropd depth-eval`: the paper's depth table (RMSE, MAE, AbsRel, their coefficients of variation
// over frames, Scale CV, median scale) of a depth estimator against the sensor depth of any
// sequence that has it (TUM layout, read with io::TumRgbdReader). Scaling strategies as in the
// paper's ablation: raw predictions, one global scale (given, or calibrated offline on the same
// sequence in a first pass), or per-frame oracle median scaling. Results go to stdout (a table, or
// one JSON object with --json); logs go to stderr.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <iostream>
#include <memory>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "dropd/app/cli_checks.h"
#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/eval/depth_metrics.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/perception/perception_factory.h"

namespace dropd::app {
namespace {

struct DepthEvalArgs {
  std::string dataset;
  std::string depth = "fastdepth";
  std::string preset = "generic";
  std::string scaling = "raw";
  std::optional<double> global_scale;
  std::optional<float> d_min;
  std::optional<float> d_max;
  std::string range_mode = "reject";
  std::string device = "cpu";
  int max_frames = 0;
  double max_reference_depth = 0.0;
  bool json = false;
};

perception::DepthEstimatorOptions EstimatorOptions(const DepthEvalArgs& args,
                                                   const std::string& scaling, double scale) {
  perception::DepthEstimatorOptions options;
  options.model = args.depth;
  options.preset = args.preset;
  options.device = args.device;
  options.scaling.strategy = scaling;
  options.scaling.global_scale = scale;
  if (args.d_min || args.d_max) {
    perception::DepthRangeOptions range;
    range.d_min = args.d_min.value_or(range.d_min);
    range.d_max = args.d_max.value_or(range.d_max);
    range.mode = args.range_mode;
    options.range = range;
  }
  return options;
}

struct EvalRun {
  eval::DepthSequenceMetrics summary;
  std::vector<double> ms;
  std::string estimator;
  int unreadable = 0;
};

EvalRun RunPass(const DepthEvalArgs& args, const std::string& scaling, double scale) {
  io::TumRgbdReader::Options reader_options;
  reader_options.require_depth = true;
  io::TumRgbdReader reader(args.dataset, reader_options);
  if (!reader.HasDepth()) {
    throw InputError(args.dataset, "depth-eval needs a sequence with sensor depth (depth.txt)");
  }
  auto estimator = perception::MakeDepthEstimator(EstimatorOptions(args, scaling, scale));
  eval::DepthMetricsOptions metric_options;
  metric_options.max_reference_depth = args.max_reference_depth;
  eval::DepthMetricsAccumulator accumulator(metric_options);
  EvalRun run;
  run.estimator = estimator->Name();
  while (auto frame = reader.Next()) {
    if (args.max_frames > 0 && static_cast<int>(frame->index) >= args.max_frames) break;
    if (!frame->ok() || !frame->has_depth()) {
      ++run.unreadable;
      spdlog::warn("frame {} skipped: {}", frame->index, frame->error);
      continue;
    }
    Stopwatch watch;
    const cv::Mat depth = estimator->Estimate(*frame);
    run.ms.push_back(watch.ElapsedMs());
    const auto& m = accumulator.Add(depth, frame->depth);
    spdlog::debug("frame {}: rmse {:.3f} mae {:.3f} absrel {:.3f} scale {:.3f} ({} px)",
                  frame->index, m.rmse, m.mae, m.abs_rel, m.median_scale, m.num_pixels);
  }
  run.summary = accumulator.Summary();
  if (run.summary.num_frames == 0) {
    throw InputError(args.dataset,
                     "no frame had pixels valid in both the prediction and the sensor");
  }
  return run;
}

void PrintTable(const DepthEvalArgs& args, const EvalRun& run, double scale) {
  const auto& s = run.summary;
  std::printf("depth-eval: %s on %s, scaling %s", run.estimator.c_str(), args.dataset.c_str(),
              args.scaling.c_str());
  if (args.scaling == "global") std::printf(" (scale %.4f)", scale);
  std::printf(
      "\nframes %d (skipped %d, unreadable %d), %.0f valid pixels per frame, "
      "%.1f ms per frame (median)\n",
      s.num_frames, s.num_skipped, run.unreadable, s.mean_valid_pixels, stats::Median(run.ms));
  std::printf("%-24s %9s %9s %8s %9s %8s %8s %10s %13s\n", "Method", "RMSE (m)", "MAE (m)",
              "AbsRel", "Scale CV", "RMSE CV", "MAE CV", "AbsRel CV", "median scale");
  std::printf("%-24s %9.3f %9.3f %8.3f %9.4f %8.3f %8.3f %10.3f %13.3f\n", run.estimator.c_str(),
              s.rmse, s.mae, s.abs_rel, s.scale_cv, s.rmse_cv, s.mae_cv, s.abs_rel_cv,
              s.median_scale);
}

void PrintJson(const DepthEvalArgs& args, const EvalRun& run, double scale) {
  const auto& s = run.summary;
  nlohmann::json out = {{"dataset", args.dataset},
                        {"estimator", run.estimator},
                        {"scaling", args.scaling},
                        {"frames", s.num_frames},
                        {"skipped", s.num_skipped},
                        {"unreadable", run.unreadable},
                        {"rmse", s.rmse},
                        {"mae", s.mae},
                        {"abs_rel", s.abs_rel},
                        {"rmse_cv", s.rmse_cv},
                        {"mae_cv", s.mae_cv},
                        {"abs_rel_cv", s.abs_rel_cv},
                        {"scale_cv", s.scale_cv},
                        {"median_scale", s.median_scale},
                        {"mean_valid_pixels", s.mean_valid_pixels},
                        {"median_ms_per_frame", stats::Median(run.ms)}};
  if (args.scaling == "global") out["global_scale"] = scale;
  std::cout << out.dump(2) << "\n";
}

int RunDepthEval(const DepthEvalArgs& args) {
  double scale = args.global_scale.value_or(1.0);
  if (args.scaling == "global" && !args.global_scale) {
    // Offline calibration: the median over frames of the raw per-frame median scales. It uses the
    // evaluated sequence itself, so it is an upper bound on what a calibration elsewhere gives.
    scale = RunPass(args, "raw", 1.0).summary.median_scale;
    spdlog::info("global scale calibrated on the sequence itself: {:.4f}", scale);
  }
  const EvalRun run = RunPass(args, args.scaling, scale);
  if (args.json) {
    PrintJson(args, run, scale);
  } else {
    PrintTable(args, run, scale);
  }
  return 0;
}

}  // namespace

void AddDepthEvalCommand(CLI::App& app, CommandRunner* runner) {
  auto* cmd = app.add_subcommand("depth-eval",
                                 "Depth accuracy and temporal consistency of a "
                                 "depth estimator against sensor depth");
  auto args = std::make_shared<DepthEvalArgs>();
  cmd->add_option("--dataset", args->dataset, "sequence folder with sensor depth (TUM layout)")
      ->required();
  cmd->add_option("--depth", args->depth, "sensor | fastdepth | a .onnx / .pt depth model")
      ->capture_default_str();
  cmd->add_option("--preset", args->preset,
                  "for a model path: generic | fastdepth | depth_anything_v2_metric | unidepth_v2")
      ->capture_default_str();
  cmd->add_option("--scaling", args->scaling, "raw | global | oracle")
      ->check(CLI::IsMember({"raw", "global", "oracle"}))
      ->capture_default_str();
  cmd->add_option("--global-scale", args->global_scale,
                  "scale for --scaling global (default: calibrated on the sequence)");
  cmd->add_option("--d-min", args->d_min, "override depth.d_min (m)");
  cmd->add_option("--d-max", args->d_max, "override depth.d_max (m)");
  cmd->add_option("--range-mode", args->range_mode, "reject | clamp")
      ->check(CLI::IsMember({"reject", "clamp"}))
      ->capture_default_str();
  cmd->add_option("--device", args->device, "cpu | cuda")
      ->check(CLI::IsMember({"cpu", "cuda"}))
      ->capture_default_str();
  cmd->add_option("--max-frames", args->max_frames, "evaluate only the first N frames (0 = all)")
      ->check(NonNegativeInteger());
  cmd->add_option("--max-reference-depth", args->max_reference_depth,
                  "ignore sensor depth beyond this (m, 0 = no limit)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--json", args->json, "print one JSON object instead of the table");
  cmd->callback([runner, args] { *runner = [args] { return RunDepthEval(*args); }; });
}

}  // namespace dropd::app
