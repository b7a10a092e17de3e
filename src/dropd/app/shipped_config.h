#pragma once

// Finds a config file that ships in the repository's configs/ folder when a command's default
// names one (`dropd bench speed` compares against configs/realtime.yaml), so that the default works
// from any folder, not only from the repository root. Candidates, first match wins:
//   1. configs/<name> under the current folder (the repository root, where the docs' commands run;
//      also lets a user put an edited copy there),
//   2. <source tree>/configs/<name>, the checkout this binary was built from (compiled in).
// An explicitly given path is never looked up this way: it means what it says.

#include <filesystem>
#include <string>
#include <vector>

namespace dropd::app {

// The places FindShippedConfig tries for `name` ("realtime.yaml"), in order, without duplicates.
std::vector<std::filesystem::path> ShippedConfigCandidates(const std::string& name);

// The first candidate that is a regular file. ConfigError naming `flag` and every place tried if
// there is none (a binary copied away from its source tree, a source tree without the file).
std::filesystem::path FindShippedConfig(const std::string& name, const std::string& flag);

}  // namespace dropd::app
