// `dropd run`: the full pipeline on one sequence, with results written to an output folder.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "dropd/app/commands.h"
#include "dropd/app/interrupt_handler.h"
#include "dropd/app/progress_bar.h"
#include "dropd/app/run_options.h"
#include "dropd/app/run_outputs.h"
#include "dropd/app/run_session.h"

namespace dropd::app {
namespace {

int RunMain(const RunFlags& flags) {
  RunConfig config = ResolveRunConfig(flags);
  LogRunConfig(config);
  Pipeline pipeline(config);
  const std::filesystem::path out_dir = flags.out;
  std::filesystem::create_directories(out_dir);
  ProgressBar progress("dropd run");
  RunHooks hooks;
  hooks.stop = InstallInterruptHandler();
  hooks.progress = [&](std::size_t done, std::optional<std::size_t> total) { progress.Update(done, total); };
  hooks.periodic = [&] { WriteTrajectories(out_dir, pipeline.slam()); };
  const RunResult run = RunSession(pipeline, config, hooks);
  progress.Finish();
  const nlohmann::json metrics = WriteRunOutputs(out_dir, run, pipeline, config);
  if (flags.save_map) pipeline.slam().SaveMap(*flags.save_map);
  if (flags.json) {
    std::printf("%s\n", metrics.dump(2).c_str());
  } else {
    std::printf("%s", FormatRunSummary(metrics, out_dir).c_str());
  }
  return run.interrupted ? 130 : 0;
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandRunner* runner) {
  auto flags = std::make_shared<RunFlags>();
  auto* cmd = app.add_subcommand("run", "Run DropD-SLAM on a sequence and write trajectory, map and metrics");
  AddRunFlags(cmd, flags.get());
  cmd->callback([runner, flags] { *runner = [flags] { return RunMain(*flags); }; });
}

}  // namespace dropd::app
