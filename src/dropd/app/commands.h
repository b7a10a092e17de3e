#pragma once

// Each `dropd` subcommand lives in its own <name>_command.cc and registers itself on the CLI11 app
// through one of these functions. The callback runs the command and returns the process exit code.

#include <CLI/CLI.hpp>

#include <functional>

namespace dropd::app {

// Set by a command's callback; read by main() after parsing.
using CommandRunner = std::function<int()>;

void AddEvalCommand(CLI::App& app, CommandRunner* runner);
void AddDepthEvalCommand(CLI::App& app, CommandRunner* runner);
void AddSimCommand(CLI::App& app, CommandRunner* runner);
void AddRunCommand(CLI::App& app, CommandRunner* runner);
void AddInspectCommand(CLI::App& app, CommandRunner* runner);
void AddVocabCommand(CLI::App& app, CommandRunner* runner);
void AddBatchCommand(CLI::App& app, CommandRunner* runner);
void AddBenchCommand(CLI::App& app, CommandRunner* runner);
// `dropd bench suite`, a subcommand of `bench` (suite_command.cc).
void AddBenchSuiteCommand(CLI::App* bench, CommandRunner* runner);
// `dropd bench speed`, a subcommand of `bench` (speed_command.cc).
void AddBenchSpeedCommand(CLI::App* bench, CommandRunner* runner);
void AddAblateCommand(CLI::App& app, CommandRunner* runner);
void AddDemoCommand(CLI::App& app, CommandRunner* runner);
void AddReportCommand(CLI::App& app, CommandRunner* runner);
void AddModelCommand(CLI::App& app, CommandRunner* runner);

}  // namespace dropd::app
