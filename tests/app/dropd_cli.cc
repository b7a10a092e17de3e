#include "app/dropd_cli.h"

#include <sys/wait.h>

#include <cstdlib>
#include <fstream>
#include <sstream>

namespace dropd::testing {

std::string ReadAll(const std::filesystem::path& path) {
  std::ifstream in(path);
  std::stringstream s;
  s << in.rdbuf();
  return s.str();
}

std::string Quote(const std::string& s) { return "'" + s + "'"; }

CliResult RunDropd(const std::string& args, const std::filesystem::path& dir) {
  const std::string binary = std::string(DROPD_BINARY_DIR) + "/bin/dropd";
  const auto out = dir / "stdout.txt";
  const auto err = dir / "stderr.txt";
  const std::string command = Quote(binary) + " " + args + " > " + Quote(out.string()) + " 2> " +
                              Quote(err.string()) + " < /dev/null";
  const int status = std::system(command.c_str());
  CliResult result;
  result.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  result.out = ReadAll(out);
  result.err = ReadAll(err);
  std::filesystem::remove(out);
  std::filesystem::remove(err);
  return result;
}

}  // namespace dropd::testing
