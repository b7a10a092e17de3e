// `dropd run`: the full pipeline on one sequence, with results written to an output folder.

#include <spdlog/spdlog.h>

#include <cstdio>
#include <filesystem>

#include "dropd/app/commands.h"
#include "dropd/app/run_job.h"
#include "dropd/app/run_options.h"

namespace dropd::app {
namespace {

int RunMain(const RunFlags& flags) {
  RunConfig config = ResolveRunConfig(flags);
  LogRunConfig(config);
  RunJobOptions options;
  options.out_dir = flags.out;
  options.report = flags.report;
  options.save_map = flags.save_map;
  const RunJobResult job = RunToFolder(config, options);
  if (flags.json) {
    std::printf("%s\n", job.metrics.dump(2).c_str());
  } else {
    std::printf("%s", FormatRunSummary(job.metrics, options.out_dir).c_str());
    if (job.report) std::printf("  report %s\n", job.report->string().c_str());
  }
  return job.interrupted ? 130 : 0;
}

}  // namespace

void AddRunCommand(CLI::App& app, CommandRunner* runner) {
  auto flags = std::make_shared<RunFlags>();
  auto* cmd = app.add_subcommand("run", "Run DropD-SLAM on a sequence and write trajectory, map and metrics");
  AddRunFlags(cmd, flags.get());
  cmd->callback([runner, flags] { *runner = [flags] { return RunMain(*flags); }; });
}

}  // namespace dropd::app
