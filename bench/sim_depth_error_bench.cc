// Statistics that the simulated depth presets actually produce on rendered depth
// (docs/benchmarks.md, "Simulator"; docs/simulator.md for the structured preset): per-frame scale
// (median predicted / true) CV and median, its lag-1 autocorrelation, per-frame RMSE and AbsRel raw
// and after per-frame median scaling, RMSE CV. The shape columns, after per-frame median scaling:
// AbsRel on photo pixels, the texture slope (regression of the log error's local part on the
// luminance above its blur, on photo pixels: what texture_depth_gain sets), the far/near ratio
// (median scaled ratio at 3-6 m over that at 1-2 m: < 1 is far-range compression) and the AbsRel
// within 2 px of a depth discontinuity.
//
//   sim_depth_error_bench [--frames 1000] [--size 160x120] [--scenario static_room]
//                         [--profile NAME=FILE.yaml ...] [--fastdepth] [--photo-dir DIR]
//
// --profile adds a row for a custom error model: the depth_error.* keys of FILE applied on top of
// the dav2 preset (what `dropd run --depth simulated:dav2 --config FILE` uses). --fastdepth adds a
// row for the real FastDepth network (DROPD_MODELS) run on the rendered colour images: what the
// presets are calibrated against.

#include <CLI/CLI.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <cstdio>
#include <functional>
#include <string>
#include <vector>

#include "dropd/core/statistics.h"
#include "dropd/core/yaml_reader.h"
#include "dropd/perception/perception_factory.h"
#include "dropd/sim/depth_error_model.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/structured_depth_error.h"

namespace {

constexpr double kTextureSigma = 0.02;  // as the structured preset's texture_depth_sigma
constexpr double kEdgeJump = 0.1;       // relative depth step of a discontinuity
constexpr int kEdgeBand = 2;            // pixels around it

struct FrameError {
  double scale, rmse, rmse_aligned, abs_rel, abs_rel_aligned;
};

struct ShapeSums {  // accumulated over all frames
  std::vector<double> photo_rel, edge_rel, near_ratio, far_ratio;
  double sxy = 0.0, sxx = 0.0;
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

// The log error's local part (minus its blur over the photo pixels) against the luminance's
// local part: smooth errors (scale, bias, bending) do not enter the texture slope.
void TextureSlope(const cv::Mat& log_error, const cv::Mat& weight, const cv::Mat& texture,
                  double sigma, ShapeSums* s) {
  cv::Mat num, den;
  cv::GaussianBlur(log_error.mul(weight), num, cv::Size(), sigma);
  cv::GaussianBlur(weight, den, cv::Size(), sigma);
  for (int i = 0; i < static_cast<int>(log_error.total()); ++i) {
    if (weight.at<float>(i) <= 0.0f || den.at<float>(i) < 1e-3f) continue;
    const double local = log_error.at<float>(i) - num.at<float>(i) / den.at<float>(i);
    s->sxy += texture.at<float>(i) * local;
    s->sxx += static_cast<double>(texture.at<float>(i)) * texture.at<float>(i);
  }
}

void MeasureShape(const cv::Mat& pred, const dropd::sim::RenderedFrame& f, double scale,
                  ShapeSums* s) {
  const double sigma = kTextureSigma * f.image.cols;
  const cv::Mat texture = dropd::sim::TextureLogOffset(f.image, cv::Mat(), 1.0, sigma);
  const cv::Mat bled = dropd::sim::BleedEdges(f.depth, kEdgeBand, kEdgeJump);
  cv::Mat log_error = cv::Mat::zeros(f.depth.size(), CV_32FC1);
  cv::Mat weight = cv::Mat::zeros(f.depth.size(), CV_32FC1);
  for (int i = 0; i < static_cast<int>(f.depth.total()); ++i) {
    const double p = pred.at<float>(i) / scale, z = f.depth.at<float>(i);
    if (!(p > 0.0 && z > 0.0)) continue;
    const double rel = std::fabs(p - z) / z;
    if (f.photo.at<std::uint8_t>(i) != 0) {
      s->photo_rel.push_back(rel);
      log_error.at<float>(i) = static_cast<float>(std::log(p / z));
      weight.at<float>(i) = 1.0f;
    }
    if (bled.at<float>(i) != f.depth.at<float>(i)) s->edge_rel.push_back(rel);  // near an edge
    if (z >= 1.0 && z <= 2.0) s->near_ratio.push_back(p / z);
    if (z >= 3.0 && z <= 6.0) s->far_ratio.push_back(p / z);
  }
  TextureSlope(log_error, weight, texture, sigma, s);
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

double MedianOrNan(std::vector<double> v) { return v.empty() ? NAN : dropd::stats::Median(v); }
double MeanOrNan(const std::vector<double>& v) { return v.empty() ? NAN : dropd::stats::Mean(v); }

using Predict = std::function<cv::Mat(const dropd::sim::RenderedFrame&, int)>;

// One table row; `cfg` is the configured model (nullptr for the real network).
void PrintRow(const std::string& name, const dropd::sim::DepthErrorModel::Options* cfg,
              const std::vector<dropd::sim::RenderedFrame>& frames, const Predict& predict) {
  std::vector<double> scales, logs, rmse, aligned, rel, rel_aligned;
  ShapeSums shape;
  for (int i = 0; i < static_cast<int>(frames.size()); ++i) {
    const cv::Mat pred = predict(frames[i], i);
    const FrameError e = Measure(pred, frames[i].depth);
    MeasureShape(pred, frames[i], e.scale, &shape);
    scales.push_back(e.scale);
    logs.push_back(std::log(e.scale));
    rmse.push_back(e.rmse);
    aligned.push_back(e.rmse_aligned);
    rel.push_back(e.abs_rel);
    rel_aligned.push_back(e.abs_rel_aligned);
  }
  const double median = dropd::stats::Median(scales);
  char lag[32] = "-";  // without scale variation the lag-1 autocorrelation is undefined
  if (cfg == nullptr || cfg->scale_cv > 0.0) {
    std::snprintf(lag, sizeof(lag), "%.2f (%.2f)", Lag1(logs), cfg ? cfg->scale_phi : NAN);
  }
  std::printf(
      "| %s | %.3f | %.3f | %.3f | %.3f | %.3f | %s | %.3f | %.3f | %.3f | %.3f | %.3f | %.3f | "
      "%.3f | %.3f | %.3f |\n",
      name.c_str(), cfg ? cfg->scale_cv : NAN, dropd::stats::CoefficientOfVariation(scales),
      cfg ? cfg->global_scale : NAN, median, 1.0 / median, lag, dropd::stats::Mean(rmse),
      dropd::stats::Mean(aligned), dropd::stats::Mean(rel), dropd::stats::Mean(rel_aligned),
      dropd::stats::CoefficientOfVariation(rmse), MeanOrNan(shape.photo_rel),
      shape.sxx > 0.0 ? shape.sxy / shape.sxx : NAN,
      MedianOrNan(shape.far_ratio) / MedianOrNan(shape.near_ratio), MeanOrNan(shape.edge_rel));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulated depth error statistics"};
  int frames = 1000;
  std::string size = "160x120";
  dropd::sim::ScenarioOptions options;
  app.add_option("--frames", frames, "Frames of the scenario")->capture_default_str();
  app.add_option("--size", size, "WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--scenario", options.name, "Scenario rendered")->capture_default_str();
  app.add_option("--photo-dir", options.photo_dir, "Photos of the photo_* scenarios");
  std::vector<std::string> profiles;
  app.add_option("--profile", profiles, "NAME=FILE.yaml: depth_error.* overrides of dav2");
  bool fastdepth = false;
  app.add_flag("--fastdepth", fastdepth, "Add the real FastDepth network (DROPD_MODELS)");
  CLI11_PARSE(app, argc, argv);
  options.frames = frames;
  if (std::sscanf(size.c_str(), "%dx%d", &options.width, &options.height) != 2) return 2;
  dropd::sim::Scenario s = dropd::sim::MakeScenario(options);
  dropd::sim::Renderer renderer(s.camera, s.render);
  std::vector<dropd::sim::RenderedFrame> rendered;
  for (int i = 0; i < s.num_frames; ++i) {
    rendered.push_back(renderer.Render(s.scene, *s.motion, s.FrameTime(i), 1.0 / s.fps, 0));
  }
  std::printf(
      "| preset | cfg scale CV | scale CV | cfg median | median pred/true | sensor/pred | "
      "lag-1 (cfg phi) | RMSE m | RMSE aligned m | AbsRel | AbsRel aligned | RMSE CV | "
      "AbsRel photo | texture slope | far/near | AbsRel edges |\n");
  std::printf("|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|---|\n");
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
    PrintRow(name, &o, rendered, [&](const dropd::sim::RenderedFrame& f, int i) {
      return model.Apply(f.depth, i, f.image, f.photo);
    });
  }
  if (fastdepth) {
    const dropd::perception::DepthEstimatorOptions depth_options;  // FastDepth, DROPD_MODELS
    auto network = dropd::perception::MakeDepthEstimator(depth_options);
    PrintRow("FastDepth (real network)", nullptr, rendered,
             [&](const dropd::sim::RenderedFrame& f, int i) {
               dropd::io::InputFrame frame;
               frame.index = static_cast<std::size_t>(i);
               frame.image = f.image;
               return network->Estimate(frame);
             });
  }
  return 0;
}
