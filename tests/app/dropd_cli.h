#pragma once

// Helpers of the CLI tests: run the built `dropd` binary with captured output, read files back.

#include <sys/types.h>

#include <filesystem>
#include <string>
#include <utility>
#include <vector>

#include "common/trajectory_extent.h"  // PathLength
#include "dropd/io/trajectory.h"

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

// Starts `dropd args...` without waiting, as the leader of a new process group (so a test can
// signal the group), stdin from /dev/null, stdout/stderr into `dir`/stdout.txt and stderr.txt.
// Returns the pid, or -1 if it could not be started.
pid_t SpawnDropd(const std::vector<std::string>& args, const std::filesystem::path& dir);

// DROPD_BINARY_DIR/test_scratch/<suite>.<pid>, created empty: a fixture folder shared by the tests
// of one suite within a process (ctest runs each test as its own process, in parallel).
std::filesystem::path ProcessScratchDir(const std::string& suite);

// Renders a tiny static_room sequence (160x120, `frames` frames) into `root`/seq with `dropd sim`;
// `root` is emptied first.
CliResult RenderTinySequence(const std::filesystem::path& root, int frames);

// The ATE of a camera that never moves, against the ground truth in `groundtruth` (TUM file): the
// RMS distance of the true positions from their centroid, which is where the best alignment puts a
// constant estimate. Accuracy bounds of end-to-end tests are checked to lie well below it, so a
// frozen estimate cannot pass them.
// Only the poses stamped in [begin, end] count (a clip of a longer ground truth).
double FrozenCameraAte(const std::filesystem::path& groundtruth, double begin = -1e300,
                       double end = 1e300);
// First and last timestamp of a TUM list (rgb.txt): the time span of a sequence or clip.
std::pair<double, double> ListTimeSpan(const std::filesystem::path& list);

// Single-quotes a path or argument for the shell.
std::string Quote(const std::string& s);

}  // namespace dropd::testing
