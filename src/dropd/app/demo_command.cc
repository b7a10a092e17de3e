// `dropd demo`: shows DropD-SLAM working with nothing downloaded. It renders a short dynamic
// synthetic sequence (walking_people: people walking close to a slowly moving camera), runs the
// full pipeline on it with the simulator's predicted-depth error model (preset dav2) and its
// ground-truth masks, and writes a run folder with report.html. When DROPD_MODELS and DROPD_DATA
// point at the pretrained networks and the real TUM fr1/xyz clip, it also runs the real networks
// (FastDepth, Key.Net, YOLOv8-seg) on that clip. It prints where each report is and its headline
// numbers.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/commands.h"
#include "dropd/app/interrupt_handler.h"
#include "dropd/app/run_job.h"
#include "dropd/core/resource_paths.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/sequence_generator.h"

namespace dropd::app {
namespace {

// Long enough for the map to grow and the people to cross the view, short enough that the whole
// demo stays under about two minutes on a 2-core CPU (docs/report.md has the measurement).
constexpr int kDefaultFrames = 150;
constexpr int kQuickFrames = 40;      // --quick: a smoke test in well under a minute
constexpr int kQuickRealFrames = 20;  // --quick: frames of the real clip
constexpr double kCmPerM = 100.0;
constexpr const char* kScenario = "walking_people";

struct DemoArgs {
  std::string out = "dropd_demo";
  int frames = 0;  // 0: kDefaultFrames, or kQuickFrames with --quick
  bool quick = false;
  bool synthetic_only = false;
};

std::filesystem::path RenderSequence(const std::filesystem::path& dir, int frames) {
  sim::ScenarioOptions options;
  options.name = kScenario;
  options.frames = frames;
  sim::Scenario scenario = sim::MakeScenario(options);
  spdlog::info("demo: rendering {} frames of '{}' into {}", scenario.num_frames, kScenario,
               dir.string());
  const sim::GenerationStats stats = sim::GenerateSequence(&scenario, dir, /*overwrite=*/true);
  spdlog::info("demo: rendered in {:.1f} s", stats.total_seconds);
  return dir;
}

std::string Headline(const std::string& name, const RunJobResult& job) {
  const nlohmann::json& m = job.metrics;
  std::string line = name + "\n";
  char buffer[256];
  if (m.contains("ate_se3")) {
    std::snprintf(buffer, sizeof(buffer), "  ATE RMSE se3 %.2f cm, sim3 %.2f cm (scale %.3f)\n",
                  kCmPerM * m["ate_se3"].value("rmse", 0.0),
                  kCmPerM * m["ate_sim3"].value("rmse", 0.0), m["ate_sim3"].value("scale", 1.0));
    line += buffer;
  } else {
    line += "  no ATE: " + m.value("evaluation_note", std::string("no ground truth")) + "\n";
  }
  std::snprintf(buffer, sizeof(buffer), "  tracked %d of %d frames, %d keyframes, %.1f FPS\n",
                m.value("tracked_frames", 0), m.value("frames", 0), m.value("keyframes", 0),
                m.value("fps", 0.0));
  line += buffer;
  if (job.report) line += "  report " + job.report->string() + "\n";
  return line;
}

RunJobResult RunOne(const RunConfig& config, const std::filesystem::path& out,
                    const std::string& label) {
  RunJobOptions options;
  options.out_dir = out;
  options.report = true;
  options.progress_label = label;
  return RunToFolder(config, options);
}

// The three networks and the clip, or what is missing.
std::optional<std::filesystem::path> RealClip(std::vector<std::string>* missing) {
  for (const char* model : {kFastDepthModel, kKeyNetModel, kYoloSegModel}) {
    if (!FindModel(model)) missing->push_back(std::string("DROPD_MODELS/") + model);
  }
  const auto clip = FindData(kTumFr1XyzClip);
  if (!clip) missing->push_back(std::string("DROPD_DATA/") + kTumFr1XyzClip);
  if (!missing->empty()) return std::nullopt;
  return clip;
}

int RunDemo(const DemoArgs& args) {
  const std::filesystem::path out = args.out;
  const int frames = args.frames > 0 ? args.frames : args.quick ? kQuickFrames : kDefaultFrames;
  std::string summary = "DropD-SLAM demo\n";

  RunConfig synthetic = LoadRunConfig("");
  synthetic.dataset = RenderSequence(out / "sequence", frames).string();
  synthetic.depth.model = "simulated:dav2";
  synthetic.segmentation.model = "gt";
  synthetic.keypoints.detector = "orb";  // needs no model file
  const RunJobResult sim_job = RunOne(synthetic, out / "synthetic", "demo synthetic");
  summary += Headline("synthetic " + std::string(kScenario) + " (" + std::to_string(frames) +
                          " frames, simulated dav2 depth, ground-truth masks, ORB)",
                      sim_job);
  bool interrupted = sim_job.interrupted;

  std::vector<std::string> missing;
  const auto clip = args.synthetic_only ? std::nullopt : RealClip(&missing);
  if (clip && !interrupted) {
    RunConfig real = LoadRunConfig("");
    real.dataset = clip->string();
    real.depth.model = "fastdepth";
    real.keypoints.detector = "keynet";
    real.segmentation.model = "yolo";
    if (args.quick) real.max_frames = kQuickRealFrames;
    const RunJobResult real_job = RunOne(real, out / "tum_fr1_xyz", "demo fr1/xyz");
    summary += Headline("real TUM fr1/xyz clip (FastDepth, Key.Net, YOLOv8n-seg)", real_job);
    interrupted = real_job.interrupted;
  } else if (!args.synthetic_only) {
    summary += "real networks: skipped, missing";
    for (const auto& m : missing) summary += " " + m;
    summary += " (set DROPD_MODELS and DROPD_DATA, docs/models.md)\n";
  }
  std::printf("%s", summary.c_str());
  return interrupted ? InterruptExitCode() : 0;
}

}  // namespace

void AddDemoCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<DemoArgs>();
  auto* cmd = app.add_subcommand(
      "demo",
      "Render a dynamic synthetic sequence, run DropD-SLAM on it (and on the real clip when "
      "the models are installed) and write HTML reports");
  cmd->add_option("--out", args->out, "Output folder")->capture_default_str();
  cmd->add_option("--frames", args->frames, "Synthetic frames (default 150, 40 with --quick)")
      ->check(CLI::NonNegativeNumber);
  cmd->add_flag("--quick", args->quick, "A short smoke test (fewer frames)");
  cmd->add_flag("--synthetic-only", args->synthetic_only, "Skip the real-network run");
  cmd->callback([runner, args] { *runner = [args] { return RunDemo(*args); }; });
}

}  // namespace dropd::app
