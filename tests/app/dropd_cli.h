#pragma once

// Helpers of the CLI tests: run the built `dropd` binary with captured output, read files back.

#include <filesystem>
#include <string>

namespace dropd::testing {

struct CliResult {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string ReadAll(const std::filesystem::path& path);

// Runs `dropd <args>` (arguments already quoted as needed) with stdout and stderr captured in
// files of `dir`, which are removed again.
CliResult RunDropd(const std::string& args, const std::filesystem::path& dir);

// Single-quotes a path or argument for the shell.
std::string Quote(const std::string& s);

}  // namespace dropd::testing
