#include "dropd/io/timestamped_list.h"

#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/text_fields.h"

namespace dropd::io {
namespace {
constexpr int kMinDecimals = 6;
}

std::vector<TimestampedEntry> ReadTimestampedList(const std::filesystem::path& list_file) {
  const std::string file = list_file.string();
  std::ifstream in = OpenTextFile(list_file);
  const std::filesystem::path folder = list_file.parent_path();
  std::vector<TimestampedEntry> entries;
  std::string text;
  int line = 0;
  while (std::getline(in, text)) {
    ++line;
    if (IsCommentOrBlank(text)) continue;
    const auto fields = SplitFields(text);
    if (fields.size() != 2) {
      throw InputError(
          file, line,
          "expected 2 fields 'timestamp relative_path', found " + std::to_string(fields.size()));
    }
    TimestampedEntry entry;
    entry.timestamp = ParseFiniteDouble(fields[0], file, line, "timestamp");
    if (!entries.empty()) {
      CheckIncreasingTimestamp(entries.back().timestamp, entries.back().line, entry.timestamp, file,
                               line);
    }
    entry.relative_path = fields[1];
    entry.path = folder / fields[1];
    entry.line = line;
    entries.push_back(std::move(entry));
  }
  if (in.bad()) throw InputError(file, "read error");
  if (entries.empty()) throw InputError(file, "list has no entries");
  return entries;
}

void WriteTimestampedList(const std::filesystem::path& list_file,
                          const std::vector<TimestampedEntry>& entries,
                          const std::string& description) {
  std::ostringstream text;
  text << "# " << description << "\n# timestamp filename\n";
  for (std::size_t i = 0; i < entries.size(); ++i) {
    if (i > 0 && !(entries[i].timestamp > entries[i - 1].timestamp)) {
      throw InputError(list_file.string(), "timestamps are not strictly increasing at entry " +
                                               std::to_string(i) + "; nothing written");
    }
    if (entries[i].relative_path.find_first_of(" \t\n") != std::string::npos) {
      throw InputError(list_file.string(), "path '" + entries[i].relative_path +
                                               "' contains whitespace; nothing written");
    }
    text << FormatDouble(entries[i].timestamp, kMinDecimals) << ' ' << entries[i].relative_path
         << '\n';
  }
  WriteFileAtomically(list_file, text.str());
}

}  // namespace dropd::io
