#pragma once

// TUM's file lists (rgb.txt, depth.txt, and DropD's mask.txt): one "timestamp relative_path" per
// line, '#' comments and blank lines allowed, timestamps strictly increasing. Paths are relative to
// the folder of the list file.

#include <filesystem>
#include <string>
#include <vector>

#include "dropd/core/types.h"

namespace dropd::io {

struct TimestampedEntry {
  Timestamp timestamp = 0.0;
  std::string relative_path;   // as written in the list
  std::filesystem::path path;  // resolved against the list's folder
  int line = 0;                // line in the list file, for messages
};

// Throws InputError naming file and line for a wrong field count, an unparsable, NaN or infinite
// timestamp, a duplicate or decreasing timestamp, and for a list without entries.
std::vector<TimestampedEntry> ReadTimestampedList(const std::filesystem::path& list_file);

// Writes a list atomically; `description` becomes the first comment line (e.g. "color images").
// Uses timestamp and relative_path of each entry.
void WriteTimestampedList(const std::filesystem::path& list_file,
                          const std::vector<TimestampedEntry>& entries,
                          const std::string& description);

}  // namespace dropd::io
