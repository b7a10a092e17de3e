#include "dropd/io/text_fields.h"

#include <charconv>
#include <cmath>
#include <system_error>

#include "dropd/core/errors.h"
#include "dropd/core/regular_file.h"

namespace dropd::io {
namespace {

// Room for the longest fixed-notation double (about 330 digits for 1e308).
constexpr std::size_t kFormatBufferSize = 400;

bool IsSeparator(char c, bool commas) {
  return c == ' ' || c == '\t' || c == '\r' || c == '\n' || (commas && c == ',');
}

std::string_view WithoutPlus(const std::string& text) {
  std::string_view view(text);
  if (view.size() > 1 && view.front() == '+') view.remove_prefix(1);
  return view;
}

}  // namespace

std::ifstream OpenTextFile(const std::filesystem::path& path) {
  CheckRegularFile(path, kMaxTextFileBytes);
  std::ifstream in(path);
  if (!in) throw InputError(path.string(), "cannot open file for reading");
  return in;
}

bool IsCommentOrBlank(const std::string& line) {
  for (char c : line) {
    if (c == '#') return true;
    if (!IsSeparator(c, false)) return false;
  }
  return true;
}

std::vector<std::string> SplitFields(const std::string& line, bool commas_are_separators) {
  std::vector<std::string> fields;
  std::string current;
  for (char c : line) {
    if (IsSeparator(c, commas_are_separators)) {
      if (!current.empty()) fields.push_back(std::move(current));
      current.clear();
    } else {
      current.push_back(c);
    }
  }
  if (!current.empty()) fields.push_back(std::move(current));
  return fields;
}

double ParseFiniteDouble(const std::string& text, const std::string& file, int line,
                         const std::string& what) {
  const std::string_view view = WithoutPlus(text);
  double value = 0.0;
  const auto [end, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (ec == std::errc::result_out_of_range) {
    throw InputError(file, line, what + " '" + text + "' is out of range");
  }
  if (ec != std::errc() || end != view.data() + view.size()) {
    throw InputError(file, line, what + " '" + text + "' is not a number");
  }
  if (!std::isfinite(value)) {
    throw InputError(file, line, what + " '" + text + "' is not finite (NaN or infinity)");
  }
  return value;
}

long long ParseInteger(const std::string& text, const std::string& file, int line,
                       const std::string& what) {
  const std::string_view view = WithoutPlus(text);
  long long value = 0;
  const auto [end, ec] = std::from_chars(view.data(), view.data() + view.size(), value);
  if (ec != std::errc() || end != view.data() + view.size()) {
    throw InputError(file, line, what + " '" + text + "' is not an integer");
  }
  return value;
}

std::string FormatDouble(double value, int min_decimals) {
  char buffer[kFormatBufferSize];
  const auto result =
      std::to_chars(buffer, buffer + sizeof(buffer), value, std::chars_format::fixed);
  std::string text(buffer, result.ptr);
  if (!std::isfinite(value)) return text;
  std::size_t point = text.find('.');
  if (point == std::string::npos) {
    if (min_decimals <= 0) return text;
    text.push_back('.');
    point = text.size() - 1;
  }
  const int decimals = static_cast<int>(text.size() - point - 1);
  if (decimals < min_decimals) text.append(static_cast<std::size_t>(min_decimals - decimals), '0');
  return text;
}

void CheckIncreasingTimestamp(Timestamp previous, int previous_line, Timestamp timestamp,
                              const std::string& file, int line) {
  if (timestamp == previous) {
    throw InputError(file, line,
                     "duplicate timestamp " + FormatDouble(timestamp, 6) + " (also on line " +
                         std::to_string(previous_line) + ")");
  }
  if (timestamp < previous) {
    throw InputError(file, line,
                     "timestamps are not increasing: " + FormatDouble(timestamp, 6) +
                         " comes after " + FormatDouble(previous, 6) + " (line " +
                         std::to_string(previous_line) + ")");
  }
}

}  // namespace dropd::io
