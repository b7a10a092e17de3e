// backend_variants_bench: one front end, several back ends. The front end (depth network,
// keypoints, masks) runs once over the sequence and its FeatureFrames are kept; then each variant
// config builds a fresh back end, tracks those frames in deterministic sequential mode and is
// scored against the sequence's ground truth. Back-end ablations on real networks then cost the
// network time once instead of once per setting (FastDepth on 240 frames takes longer than the
// back end). A variant file is layered over the base --config; only its `slam.*` keys take
// effect, the front end is the base one.
//
//   backend_variants_bench --dataset DIR [run flags of the base]
//       --variant base= --variant norefine=cfg/no_refine.yaml ...
//
// Markdown to stdout: ATE se3 / sim3 of the camera trajectory, sim3 of the keyframe trajectory,
// keyframes, map points and back-end wall time per variant.

#include <spdlog/spdlog.h>
#include <yaml-cpp/yaml.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include <unistd.h>

#include "dropd/app/pipeline.h"
#include "dropd/app/run_options.h"
#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/eval/ate.h"
#include "dropd/io/tum_trajectory_io.h"

namespace {

struct Args {
  dropd::app::RunFlags run;
  std::vector<std::string> variants;  // NAME=CONFIG (empty CONFIG = the base flags' config)
  std::string trajectories;           // folder for NAME.txt camera trajectories; empty = none
};

struct Variant {
  std::string name;
  std::string config;
  dropd::RunConfig resolved;  // the base flags with `config` layered over the base config
};

Variant ParseVariant(const std::string& text) {
  const auto eq = text.find('=');
  if (eq == std::string::npos || eq == 0) {
    throw dropd::ConfigError("--variant",
                             "expected NAME=CONFIG.yaml (CONFIG may be empty), got '" + text + "'");
  }
  return {text.substr(0, eq), text.substr(eq + 1), {}};
}

// The variant's keys over the base config's, so a variant file names only what it changes.
YAML::Node Merge(YAML::Node base, const YAML::Node& over) {
  if (!base.IsMap() || !over.IsMap()) return YAML::Clone(over);
  for (const auto& entry : over) {
    const std::string key = entry.first.as<std::string>();
    base[key] = Merge(base[key] ? YAML::Clone(base[key]) : YAML::Node(), entry.second);
  }
  return base;
}

// Resolved before the front end runs, so that a bad variant file fails in seconds, not after the
// network has gone over the whole sequence; the merged file lives only while it is read.
dropd::RunConfig ResolveVariant(dropd::app::RunFlags flags, const Variant& variant) {
  if (flags.config.empty() || variant.config.empty()) {
    if (!variant.config.empty()) flags.config = variant.config;
    return dropd::app::ResolveRunConfig(flags);
  }
  const YAML::Node merged = Merge(YAML::LoadFile(flags.config), YAML::LoadFile(variant.config));
  const auto path =
      std::filesystem::temp_directory_path() /
      ("backend_variants_" + std::to_string(::getpid()) + "_" + variant.name + ".yaml");
  std::ofstream(path) << merged << "\n";
  flags.config = path.string();
  dropd::RunConfig config;
  try {
    config = dropd::app::ResolveRunConfig(flags);
  } catch (...) {
    std::filesystem::remove(path);
    throw;
  }
  std::filesystem::remove(path);
  return config;
}

double Rmse(const dropd::io::Trajectory& gt, const dropd::io::Trajectory& est,
            dropd::eval::Alignment align) {
  dropd::eval::AteOptions options;
  options.align = align;
  try {
    return dropd::eval::ComputeAte(gt, est, options).rmse;
  } catch (const dropd::Error&) {
    return -1.0;  // too few poses to align: printed as negative, never mistaken for a result
  }
}

void RunVariant(const Args& args, const Variant& variant,
                const std::vector<dropd::frontend::FeatureFrame>& frames,
                const dropd::io::Trajectory& gt) {
  dropd::RunConfig config = variant.resolved;
  config.slam.threaded = false;
  dropd::app::Pipeline pipeline(config);
  auto& slam = pipeline.slam();
  const dropd::Stopwatch watch;
  for (const auto& frame : frames) slam.Track(frame);
  slam.Finish();
  const double seconds = watch.ElapsedSeconds();
  const auto trajectory = slam.CameraTrajectory();
  const auto keyframes = slam.KeyFrameTrajectory();
  using dropd::eval::Alignment;
  if (!args.trajectories.empty()) {
    std::filesystem::create_directories(args.trajectories);
    dropd::io::WriteTumTrajectory(
        std::filesystem::path(args.trajectories) / (variant.name + ".txt"), trajectory);
  }
  const auto& refiner = slam.tracker().frame_refiner();
  std::printf("| %s | %zu | %zu | %zu | %d / %d / %d | %.1f | %.1f | %.1f | %.1f |\n",
              variant.name.c_str(), trajectory.size(), keyframes.size(), slam.NumMapPoints(),
              refiner.added(), refiner.refined(), refiner.rejected(),
              1000.0 * Rmse(gt, trajectory, Alignment::kSe3),
              1000.0 * Rmse(gt, trajectory, Alignment::kSim3),
              1000.0 * Rmse(gt, keyframes, Alignment::kSim3), seconds);
  std::fflush(stdout);
}

int Run(const Args& args) {
  std::vector<Variant> variants;
  for (const auto& text : args.variants) variants.push_back(ParseVariant(text));
  if (variants.empty()) variants.push_back({"base", "", {}});
  for (Variant& variant : variants) variant.resolved = ResolveVariant(args.run, variant);
  dropd::RunConfig base = dropd::app::ResolveRunConfig(args.run);
  base.slam.threaded = false;
  dropd::app::Pipeline pipeline(base);
  const auto gt_path = pipeline.reader().GroundTruthPath();
  if (!gt_path) throw dropd::InputError(args.run.dataset, "has no ground truth");
  const auto gt = dropd::io::ReadTumTrajectory(*gt_path);
  const dropd::Stopwatch watch;
  std::vector<dropd::frontend::FeatureFrame> frames;
  while (base.max_frames == 0 || frames.size() < base.max_frames) {
    auto input = pipeline.reader().Next();
    if (!input) break;
    frames.push_back(pipeline.frontend().Process(*input));
  }
  std::printf("## backend_variants_bench: %s\n\n%zu frames, front end (%s) %.1f s\n\n",
              args.run.dataset.c_str(), frames.size(), pipeline.depth_name().c_str(),
              watch.ElapsedSeconds());
  std::printf(
      "| variant | poses | keyframes | map points | frames kept for refinement / refined / "
      "rejected | ATE se3 mm | "
      "ATE sim3 mm | keyframes sim3 mm | back end s |\n|---|---|---|---|---|---|---|---|---|\n");
  for (const auto& variant : variants) RunVariant(args, variant, frames, gt);
  return 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app("One front end, several back-end configs: ATE per variant");
  Args args;
  dropd::app::AddRunFlags(&app, &args.run);
  app.add_option("--variant", args.variants, "NAME=CONFIG.yaml (repeatable; CONFIG may be empty)");
  app.add_option("--trajectories", args.trajectories, "Write each variant's NAME.txt (TUM) here");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    return Run(args);
  } catch (const std::exception& e) {
    std::fprintf(stderr, "backend_variants_bench: %s\n", e.what());
    return 2;
  }
}
