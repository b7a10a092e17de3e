// Statistics that the simulated depth presets actually produce on rendered static_room depth
// (docs/benchmarks.md, "Simulator"): per-frame scale (median predicted / true) CV and median, its
// lag-1 autocorrelation, per-frame RMSE and AbsRel raw and after per-frame median scaling,
// RMSE CV.
//
//   sim_depth_error_bench [--frames 1000] [--size 160x120] [--profile NAME=FILE.yaml ...]
//
// --profile adds a row for a custom error model: the depth_error.* keys of FILE applied on top of
// the dav2 preset (what `dropd run --depth simulated:dav2 --config FILE` uses).

#include <CLI/CLI.hpp>

#include <cmath>
#include <cstdio>
#include <string>
#include <vector>

#include "dropd/core/statistics.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/sim/depth_error_model.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scenario.h"

namespace {

struct FrameError {
  double scale, rmse, rmse_aligned, abs_rel, abs_rel_aligned;
};

FrameError Measure(const cv::Mat& pred, const cv::Mat& truth) {
  std::vector<double> ratios;
  for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
    if (pred.at<float>(i) > 0.0f && truth.at<float>(i) > 0.0f) {
      ratios.push_back(pred.at<float>(i) / truth.at<float>(i));
    }
  }
  FrameError e{dropd::stats::Median(ratios), 0.0, 0.0, 0.0, 0.0};
  double sum = 0.0, sum_aligned = 0.0, rel = 0.0, rel_aligned = 0.0;
  int n = 0;
  for (int i = 0; i < static_cast<int>(truth.total()); ++i) {
    const double p = pred.at<float>(i), z = truth.at<float>(i);
    if (!(p > 0.0 && z > 0.0)) continue;
    sum += (p - z) * (p - z);
    sum_aligned += (p / e.scale - z) * (p / e.scale - z);
    rel += std::fabs(p - z) / z;
    rel_aligned += std::fabs(p / e.scale - z) / z;
    ++n;
  }
  e.rmse = std::sqrt(sum / n);
  e.rmse_aligned = std::sqrt(sum_aligned / n);
  e.abs_rel = rel / n;
  e.abs_rel_aligned = rel_aligned / n;
  return e;
}

double Lag1(const std::vector<double>& v) {
  const double m = dropd::stats::Mean(v);
  double num = 0.0, den = 0.0;
  for (std::size_t i = 0; i < v.size(); ++i) {
    den += (v[i] - m) * (v[i] - m);
    if (i + 1 < v.size()) num += (v[i] - m) * (v[i + 1] - m);
  }
  return num / den;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated depth error statistics"};
  int frames = 1000;
  std::string size = "160x120";
  app.add_option("--frames", frames, "Frames of static_room")->capture_default_str();
  app.add_option("--size", size, "WIDTHxHEIGHT")->capture_default_str();
  std::vector<std::string> profiles;
  app.add_option("--profile", profiles, "NAME=FILE.yaml: depth_error.* overrides of dav2");
  CLI11_PARSE(app, argc, argv);
  dropd::sim::ScenarioOptions options;
  options.name = "static_room";
  options.frames = frames;
  if (std::sscanf(size.c_str(), "%dx%d", &options.width, &options.height) != 2) return 2;
  dropd::sim::Scenario s = dropd::sim::MakeScenario(options);
  dropd::sim::Renderer renderer(s.camera, s.render);
  std::vector<cv::Mat> truth;
  for (int i = 0; i < s.num_frames; ++i) {
    truth.push_back(renderer.Render(s.scene, *s.motion, s.FrameTime(i), 1.0 / s.fps, 0).depth);
  }
  std::printf(
      "| preset | cfg scale CV | scale CV | cfg median | median pred/true | sensor/pred | "
      "lag-1 (cfg phi) | RMSE m | RMSE aligned m | AbsRel | AbsRel aligned | RMSE CV |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|\n");
  std::vector<std::pair<std::string, dropd::sim::DepthErrorModel::Options>> models;
  for (const std::string& name : dropd::sim::DepthErrorModel::PresetNames()) {
    models.emplace_back(name, dropd::sim::DepthErrorModel::Preset(name));
  }
  for (const std::string& profile : profiles) {
    const auto eq = profile.find('=');
    if (eq == std::string::npos) return 2;
    const auto yaml = dropd::YamlReader::FromFile(profile.substr(eq + 1));
    models.emplace_back(profile.substr(0, eq),
                        dropd::sim::DepthErrorModel::FromYaml(
                            yaml, "depth_error.", dropd::sim::DepthErrorModel::Preset("dav2")));
  }
  for (const auto& [name, o] : models) {
    const dropd::sim::DepthErrorModel model(o, 1);
    std::vector<double> scales, logs, rmse, aligned, rel, rel_aligned;
    for (int i = 0; i < s.num_frames; ++i) {
      const FrameError e = Measure(model.Apply(truth[i], i), truth[i]);
      scales.push_back(e.scale);
      logs.push_back(std::log(e.scale));
      rmse.push_back(e.rmse);
      aligned.push_back(e.rmse_aligned);
      rel.push_back(e.abs_rel);
      rel_aligned.push_back(e.abs_rel_aligned);
    }
    const double median = dropd::stats::Median(scales);
    // Without scale variation the lag-1 autocorrelation is undefined.
    char lag[32] = "-";
    if (o.scale_cv > 0.0) std::snprintf(lag, sizeof(lag), "%.2f (%.2f)", Lag1(logs), o.scale_phi);
    std::printf(
        "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.3f | %.3f | %.3f | %.3f | %.3f |\n",
        name.c_str(), o.scale_cv, dropd::stats::CoefficientOfVariation(scales), o.global_scale,
        median, 1.0 / median, lag, dropd::stats::Mean(rmse), dropd::stats::Mean(aligned),
        dropd::stats::Mean(rel), dropd::stats::Mean(rel_aligned),
        dropd::stats::CoefficientOfVariation(rmse));
  }
  return 0;
}
