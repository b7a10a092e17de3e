#pragma once

// Validators of command-line values shared by the subcommands. CLI11's NonNegativeNumber reports
// its range up to DBL_MAX; these say plainly what is wrong, and check the text before it is
// converted, so "-1" never wraps around into a huge std::size_t.

#include <CLI/CLI.hpp>

#include <charconv>
#include <string>

namespace dropd::app {

inline CLI::Validator NonNegativeInteger() {
  return CLI::Validator(
      [](std::string& text) -> std::string {
        long long value = 0;
        const auto [end, ec] = std::from_chars(text.data(), text.data() + text.size(), value);
        if (ec != std::errc() || end != text.data() + text.size()) {
          return "expected a whole number >= 0, got '" + text + "'";
        }
        if (value < 0) return "must be >= 0, got " + text;
        return "";
      },
      "INT>=0");
}

}  // namespace dropd::app
