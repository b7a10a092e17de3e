// `dropd sim`: renders a synthetic sequence (docs/simulator.md) in the TUM RGB-D layout, with exact
// depth, instance masks and groundtruth. Progress goes to stderr; invalid options throw
// dropd::ConfigError / InputError, which main() maps to exit code 2.

#include <spdlog/spdlog.h>

#include <memory>
#include <regex>
#include <string>

#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/sequence_generator.h"
#include "dropd/sim/sequence_writer.h"

namespace dropd::app {
namespace {

struct SimArgs {
  std::string scenario;
  std::string out;
  int frames = 0;
  std::uint64_t seed = 1;
  std::string size = "640x480";
  std::string blur = "default";
  std::string noise = "on";
  std::string groundtruth;
  std::string photo_dir = sim::kDefaultPhotoDir;
  std::string dropout;  // START:COUNT
  std::string dropout_mode = "blank";
  bool overwrite = false;
};

void ParseSize(const std::string& text, int* width, int* height) {
  static const std::regex pattern("^([0-9]{1,5})x([0-9]{1,5})$");
  std::smatch m;
  if (!std::regex_match(text, m, pattern)) {
    throw ConfigError("--size", "expected WIDTHxHEIGHT such as 640x480, got '" + text + "'");
  }
  *width = std::stoi(m[1]);
  *height = std::stoi(m[2]);
}

void ParseDropout(const std::string& text, int* start, int* count) {
  static const std::regex pattern("^([0-9]{1,7}):([0-9]{1,7})$");
  std::smatch m;
  if (!std::regex_match(text, m, pattern)) {
    throw ConfigError("--dropout", "expected START:COUNT such as 60:30, got '" + text + "'");
  }
  *start = std::stoi(m[1]);
  *count = std::stoi(m[2]);
}

// A dropout past the last frame would silently render nothing degraded.
void CheckDropoutFits(const std::string& text, int start, int count, int num_frames) {
  if (count < 1 || static_cast<long long>(start) + count > num_frames) {
    throw ConfigError("--dropout", "'" + text + "' does not fit the sequence's " +
                                       std::to_string(num_frames) +
                                       " frames (START:COUNT needs COUNT >= 1 and START + COUNT "
                                       "<= the number of frames)");
  }
}

int RunSim(const SimArgs& args) {
  sim::ScenarioOptions options;
  options.name = args.scenario;
  options.frames = args.frames;
  options.seed = args.seed;
  ParseSize(args.size, &options.width, &options.height);
  if (args.blur != "default") options.motion_blur = args.blur == "on";
  options.image_noise = args.noise == "on";
  options.groundtruth = args.groundtruth;
  options.photo_dir = args.photo_dir;
  if (!args.dropout.empty()) {
    ParseDropout(args.dropout, &options.dropout_start, &options.dropout_frames);
    options.dropout_mode = args.dropout_mode == "blur" ? sim::FrameDropout::kBlur : sim::FrameDropout::kBlank;
  }
  if (!args.groundtruth.empty() && args.scenario != "tum_replay" && args.scenario != "photo_desk") {
    throw ConfigError("--groundtruth", "only used by the tum_replay and photo_desk scenarios");
  }
  sim::SequenceWriter::CheckOutputFolder(args.out, args.overwrite);
  spdlog::info("sim: building scenario '{}' ({}x{}, seed {})", options.name, options.width,
               options.height, options.seed);
  sim::Scenario scenario = sim::MakeScenario(options);
  if (!args.dropout.empty()) {
    CheckDropoutFits(args.dropout, options.dropout_start, options.dropout_frames,
                     static_cast<int>(scenario.num_frames));
  }
  spdlog::info("sim: {} frames at {} Hz, motion '{}', {} people, blur {}", scenario.num_frames,
               scenario.fps, scenario.motion->Name(), scenario.scene.people().size(),
               scenario.render.blur_samples > 1 ? "on" : "off");
  const sim::GenerationStats stats = sim::GenerateSequence(&scenario, args.out, args.overwrite);
  spdlog::info("sim: wrote {} frames to {} in {:.1f} s ({:.1f} ms render per frame)", stats.frames,
               args.out, stats.total_seconds, stats.mean_render_ms);
  return 0;
}

}  // namespace

void AddSimCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<SimArgs>();
  auto* cmd = app.add_subcommand("sim",
                                 "Render a synthetic sequence (TUM layout with exact depth, "
                                 "instance masks and groundtruth)");
  cmd->add_option("--scenario", args->scenario, "Scenario to render")
      ->required()
      ->check(CLI::IsMember(sim::ScenarioNames()));
  cmd->add_option("--out", args->out, "Output folder (created; must be empty)")->required();
  cmd->add_option("--frames", args->frames, "Number of frames (0 = the scenario's default)")
      ->check(CLI::NonNegativeNumber)
      ->capture_default_str();
  cmd->add_option("--seed", args->seed, "Seed of every random choice")->capture_default_str();
  cmd->add_option("--size", args->size, "Image size WIDTHxHEIGHT")->capture_default_str();
  cmd->add_option("--blur", args->blur, "Motion blur (default: on for fast_motion only)")
      ->check(CLI::IsMember({"on", "off", "default"}))
      ->capture_default_str();
  cmd->add_option("--noise", args->noise, "Image sensor noise")
      ->check(CLI::IsMember({"on", "off"}))
      ->capture_default_str();
  cmd->add_option("--groundtruth", args->groundtruth,
                  "TUM groundtruth file to replay (tum_replay; photo_desk: default fr1/xyz's)");
  cmd->add_option("--photo-dir", args->photo_dir, "Photos of the photo_* scenarios (sim.photo_dir)")
      ->capture_default_str();
  cmd->add_option("--dropout", args->dropout,
                  "Forced tracking loss: START:COUNT frames get a degraded colour image");
  cmd->add_option("--dropout-mode", args->dropout_mode, "How dropped-out frames look")
      ->check(CLI::IsMember({"blank", "blur"}))
      ->capture_default_str();
  cmd->add_flag("--overwrite", args->overwrite, "Replace an earlier sequence in --out");
  cmd->callback([runner, args] { *runner = [args] { return RunSim(*args); }; });
}

}  // namespace dropd::app
