// Baseline for docs/results.md (issue "structured depth"): OpenCV contrib's frame-to-frame
// RGB-D odometry on a TUM-layout sequence, fed the same depth DropD gets (eval/
// rgbd_odometry_baseline.h), written as a TUM trajectory for `dropd eval`.
//
//   rgbd_odometry_baseline --dataset SEQ --depth sensor|fastdepth|MODEL --out traj.txt
//                          [--method rgbd|icp|rgbd_icp] [--ideal-masks]

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>

#include "dropd/eval/rgbd_odometry_baseline.h"
#include "dropd/io/tum_rgbd_reader.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/perception/perception_factory.h"

int main(int argc, char** argv) {
  CLI::App app{"OpenCV contrib RGB-D odometry baseline on a TUM-layout sequence"};
  std::string dataset, depth = "sensor", out;
  dropd::eval::RgbdOdometryBaselineOptions options;
  options.ideal_masks = false;
  app.add_option("--dataset", dataset, "TUM-layout sequence folder")->required();
  app.add_option("--depth", depth, "sensor | fastdepth | depth model file");
  app.add_option("--out", out, "TUM trajectory to write")->required();
  app.add_option("--method", options.method, "rgbd | icp | rgbd_icp");
  app.add_flag("--ideal-masks", options.ideal_masks,
               "blank the sequence's instance masks out of the depth");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  try {
    dropd::io::TumRgbdReader reader(dataset);
    std::unique_ptr<dropd::perception::DepthEstimator> estimator;
    if (depth != "sensor") {
      dropd::perception::DepthEstimatorOptions depth_options;
      depth_options.model = depth;
      estimator = dropd::perception::MakeDepthEstimator(depth_options);
    }
    const auto result =
        dropd::eval::RunRgbdOdometryBaseline(reader, *reader.Camera(), estimator.get(), options);
    dropd::io::WriteTumTrajectory(out, result.trajectory);
    std::printf("%zu poses, %d odometry failures -> %s\n", result.trajectory.size(),
                result.failures, out.c_str());
    return 0;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "rgbd_odometry_baseline: %s\n", e.what());
    return 2;
  }
}
