#pragma once

// Runs a program outside DropD (sbatch, squeue) and captures what it prints. No shell is involved:
// arguments go to the program as they are, so paths with spaces or quotes need no escaping. For
// the places where a shell does read our text (the sbatch script), ShellQuote makes one word.

#include <filesystem>
#include <optional>
#include <string>
#include <vector>

namespace dropd::app {

struct CommandOutput {
  int exit_code = -1;  // -1 if a signal ended it
  std::string out;     // everything it wrote to stdout
  std::string err;     // ... and to stderr
};

// The first executable `name` in the folders of $PATH (or `name` itself when it contains a '/').
std::optional<std::filesystem::path> FindOnPath(const std::string& name);

// Runs `argv` (argv[0] found on $PATH) with stdin from /dev/null and its output captured through
// two files in `scratch_dir`, which are removed again. Throws InputError naming argv[0] when the
// program is not on $PATH or cannot be started.
CommandOutput RunCommand(const std::vector<std::string>& argv,
                         const std::filesystem::path& scratch_dir);

// `text` as one single-quoted POSIX shell word ('it'\''s').
std::string ShellQuote(const std::string& text);

}  // namespace dropd::app
