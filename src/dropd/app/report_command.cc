// `dropd report --run DIR`: (re)builds DIR/report.html from a finished run's files (metrics.json,
// CameraTrajectory.txt, frames.csv) and the sequence's ground truth. Frame pictures exist only
// while a run goes (`dropd run --report`), so a rebuilt report has none.

#include <cstdio>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>

#include "dropd/app/commands.h"
#include "dropd/app/report_writer.h"
#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

struct ReportArgs {
  std::string run;
  std::string groundtruth;
};

int RunReport(const ReportArgs& args) {
  if (!std::filesystem::is_directory(args.run)) throw InputError(args.run, "not a folder");
  std::optional<std::filesystem::path> groundtruth;
  if (!args.groundtruth.empty()) groundtruth = args.groundtruth;
  const ReportInputs inputs = LoadReportInputs(args.run, groundtruth);
  const auto path = WriteReport(args.run, inputs);
  std::printf("report %s\n", path.string().c_str());
  return 0;
}

}  // namespace

void AddReportCommand(CLI::App& app, CommandRunner* runner) {
  auto args = std::make_shared<ReportArgs>();
  auto* cmd = app.add_subcommand("report", "Build report.html from a finished run's output folder");
  cmd->add_option("--run", args->run, "Output folder of `dropd run`")->required();
  cmd->add_option("--groundtruth", args->groundtruth,
                  "TUM ground truth (default: the run's dataset's, if it still exists)");
  cmd->callback([runner, args] { *runner = [args] { return RunReport(*args); }; });
}

}  // namespace dropd::app
