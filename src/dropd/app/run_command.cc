// `dropd run`: the full pipeline on one sequence, with results written to an output folder.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>
#include <memory>
#include <stdexcept>

#include "dropd/app/commands.h"
#include "dropd/app/interrupt_handler.h"
#include "dropd/app/output_folder.h"
#include "dropd/app/run_job.h"
#include "dropd/app/run_options.h"
#include "dropd/app/viewer_flags.h"
#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

// A run that tracked no frame has no trajectory; exiting 0 would make scripts and batch runners
// take it for a result. Unusable input (every frame unreadable or of the wrong size) is bad input,
// anything else a failure of the run itself.
void CheckSomethingTracked(const nlohmann::json& m, const RunConfig& config) {
  const int frames = m.value("frames", 0);
  if (m.value("tracked_frames", 0) > 0) return;
  const int unusable = m.value("unusable_frames", 0);
  if (frames == 0) throw InputError(config.dataset, "the sequence gave no frames");
  if (unusable == frames) {
    throw InputError(config.dataset, "none of its " + std::to_string(frames) +
                                         " frames could be used; the first: " +
                                         m.value("first_frame_error", std::string("?")));
  }
  throw std::runtime_error("tracking failed on all " + std::to_string(frames) + " frames of '" +
                           config.dataset + "' (" + std::to_string(unusable) +
                           " unusable); the results in the output folder say more");
}

int RunMain(const RunFlags& flags, const ViewerFlags& viewer_flags) {
  RunConfig config = ResolveRunConfig(flags);
  LogRunConfig(config);
  if (flags.save_map) OutputFolder::CheckWritableFile(*flags.save_map, "--save-map");
  // Before the output folder and the pipeline: a taken port fails the run before any work.
  const std::unique_ptr<viewer::LiveViewer> viewer = StartViewer(viewer_flags);
  const OutputFolder out(flags.out, flags.overwrite);
  RunJobOptions options;
  options.out_dir = out.path();
  options.report = flags.report;
  options.save_map = flags.save_map;
  options.viewer = viewer.get();
  RunJobResult job;
  try {
    job = RunToFolder(config, options);
  } catch (...) {
    out.RemoveIfCreatedAndEmpty();
    throw;
  }
  if (flags.json) {
    std::printf("%s\n", job.metrics.dump(2).c_str());
  } else {
    std::printf("%s", FormatRunSummary(job.metrics, options.out_dir).c_str());
    if (job.report) std::printf("  report %s\n", job.report->string().c_str());
  }
  if (job.interrupted) return InterruptExitCode();
  if (viewer) LingerWithDefaultSignals(*viewer);
  CheckSomethingTracked(job.metrics, config);
  return 0;
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandRunner* runner) {
  auto flags = std::make_shared<RunFlags>();
  auto viewer = std::make_shared<ViewerFlags>();
  auto* cmd = app.add_subcommand(
      "run", "Run DropD-SLAM on a sequence and write trajectory, map and metrics");
  AddRunFlags(cmd, flags.get());
  AddViewerFlags(cmd, viewer.get());
  cmd->callback(
      [runner, flags, viewer] { *runner = [flags, viewer] { return RunMain(*flags, *viewer); }; });
}

}  // namespace dropd::app
