#pragma once

// Parsing and formatting helpers shared by DropD's text formats (TUM lists and trajectories, KITTI
// poses, instance tables). Every parse failure becomes an InputError naming the file and the line,
// so all readers report bad input in the same words.

#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "dropd/core/types.h"

namespace dropd::io {

// Opens a text file for reading; InputError "file not found" / "is a folder" / "is not a regular
// file" (devices, pipes) / too large (core/regular_file.h) / "cannot open".
std::ifstream OpenTextFile(const std::filesystem::path& path);

// True for blank lines and lines whose first non-blank character is '#'.
bool IsCommentOrBlank(const std::string& line);

// Splits on spaces, tabs and carriage returns; with `commas_are_separators` also on ',' (as
// TUM's evaluate_ate.py does). Empty fields are dropped.
std::vector<std::string> SplitFields(const std::string& line, bool commas_are_separators = false);

// Parses the whole of `text` as a finite double (a leading '+' is accepted). On failure throws
// InputError(file, line, "<what> '<text>' is not a number" or "... is not finite").
double ParseFiniteDouble(const std::string& text, const std::string& file, int line,
                         const std::string& what);
// Parses the whole of `text` as a decimal integer, InputError as above.
long long ParseInteger(const std::string& text, const std::string& file, int line,
                       const std::string& what);

// Shortest decimal text that reads back to exactly `value`, padded to at least `min_decimals`
// digits after the point (so trajectories round-trip bit for bit and still look like TUM files).
std::string FormatDouble(double value, int min_decimals);

// Throws InputError(file, line, ...) unless `timestamp` is strictly after `previous`; the message
// says "duplicate timestamp" or "not increasing" and names the line of the previous entry.
void CheckIncreasingTimestamp(Timestamp previous, int previous_line, Timestamp timestamp,
                              const std::string& file, int line);

}  // namespace dropd::io
