#include "dropd/app/external_command.h"

#include <unistd.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

#include "dropd/app/batch_runner.h"
#include "dropd/core/errors.h"

namespace dropd::app {
namespace {

namespace fs = std::filesystem;

std::string Slurp(const fs::path& path) {
  std::ifstream in(path);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

bool IsExecutableFile(const fs::path& path) {
  std::error_code ec;
  return fs::is_regular_file(path, ec) && access(path.c_str(), X_OK) == 0;
}

}  // namespace

std::optional<fs::path> FindOnPath(const std::string& name) {
  if (name.empty()) return std::nullopt;
  if (name.find('/') != std::string::npos) {
    return IsExecutableFile(name) ? std::optional<fs::path>(name) : std::nullopt;
  }
  const char* path = std::getenv("PATH");
  std::istringstream folders(path == nullptr ? "" : path);
  for (std::string folder; std::getline(folders, folder, ':');) {
    // An empty entry means the current folder, as for the shell.
    const fs::path candidate = (folder.empty() ? fs::path(".") : fs::path(folder)) / name;
    if (IsExecutableFile(candidate)) return candidate;
  }
  return std::nullopt;
}

CommandOutput RunCommand(const std::vector<std::string>& argv, const fs::path& scratch_dir) {
  if (argv.empty()) throw InputError("RunCommand", "no program given");
  const std::optional<fs::path> program = FindOnPath(argv[0]);
  if (!program) throw InputError(argv[0], "not found on PATH");
  std::vector<std::string> resolved = argv;
  resolved[0] = program->string();
  fs::create_directories(scratch_dir);
  // The pid keeps two dropd processes that share an output folder from mixing their captures.
  const std::string stem = ".command." + std::to_string(getpid());
  const fs::path out_file = scratch_dir / (stem + ".out");
  const fs::path err_file = scratch_dir / (stem + ".err");
  CommandOutput output;
  output.exit_code = SpawnAndWait(resolved, out_file, err_file);
  output.out = Slurp(out_file);
  output.err = Slurp(err_file);
  std::error_code ec;
  fs::remove(out_file, ec);
  fs::remove(err_file, ec);
  return output;
}

std::string ShellQuote(const std::string& text) {
  std::string quoted = "'";
  for (const char c : text) {
    if (c == '\'') {
      quoted += "'\\''";  // close the quote, an escaped quote, reopen
    } else {
      quoted += c;
    }
  }
  return quoted + "'";
}

}  // namespace dropd::app
