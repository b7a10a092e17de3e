// dropd: the command-line front door of DropD-SLAM. Parses the subcommand, sets up logging and
// maps errors to exit codes: 0 success, 1 runtime failure, 2 bad input or configuration.

#include <CLI/CLI.hpp>
#include <spdlog/spdlog.h>

#include <exception>

#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/core/logging.h"

namespace {
constexpr int kExitRuntimeFailure = 1;
constexpr int kExitBadInput = 2;
}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"DropD-SLAM: real-time monocular SLAM with RGB-D accuracy, no depth sensor needed"};
  app.require_subcommand(1);
  app.fallthrough();  // -v / -q also work after the subcommand
  bool verbose = false;
  bool quiet = false;
  app.add_flag("-v,--verbose", verbose, "Debug-level logging");
  app.add_flag("-q,--quiet", quiet, "Only warnings and errors");
  app.set_version_flag("--version", "dropd 0.1.0");

  dropd::app::CommandRunner runner;
  dropd::app::AddRunCommand(app, &runner);
  dropd::app::AddEvalCommand(app, &runner);
  dropd::app::AddDepthEvalCommand(app, &runner);
  dropd::app::AddSimCommand(app, &runner);
  dropd::app::AddInspectCommand(app, &runner);
  dropd::app::AddVocabCommand(app, &runner);
  dropd::app::AddBatchCommand(app, &runner);
  dropd::app::AddBenchCommand(app, &runner);
  dropd::app::AddAblateCommand(app, &runner);
  dropd::app::AddDemoCommand(app, &runner);
  dropd::app::AddReportCommand(app, &runner);
  dropd::app::AddModelCommand(app, &runner);

  try {
    app.parse(argc, argv);
  } catch (const CLI::ParseError& e) {
    const int code = app.exit(e);
    return code == 0 ? 0 : kExitBadInput;
  }
  dropd::SetupLogging(quiet     ? dropd::LogLevel::kQuiet
                      : verbose ? dropd::LogLevel::kVerbose
                                : dropd::LogLevel::kNormal);
  try {
    return runner ? runner() : 0;
  } catch (const dropd::Error& e) {
    spdlog::error("{}", e.what());
    return kExitBadInput;
  } catch (const std::exception& e) {
    spdlog::error("unexpected failure: {}", e.what());
    return kExitRuntimeFailure;
  }
}
