#include "dropd/app/commands.h"

namespace dropd::app {

// Placeholder until the evaluator lands (issue: foundation); it keeps `dropd --help` meaningful.
void AddEvalCommand(CLI::App& app, CommandRunner* runner) {
  auto* cmd = app.add_subcommand("eval", "Evaluate an estimated trajectory against ground truth");
  cmd->callback([runner] { *runner = [] { return 0; }; });
}

}  // namespace dropd::app
