#pragma once

// Process-wide logging setup. Library code logs through spdlog's default logger (spdlog::info,
// spdlog::warn, ...); only the application decides the level and sinks.

#include <spdlog/spdlog.h>

#include <string>

namespace dropd {

enum class LogLevel { kQuiet, kNormal, kVerbose, kTrace };

// Installs a stderr logger with a compact pattern. kQuiet shows warnings and errors only.
void SetupLogging(LogLevel level);

// Parses "quiet|info|debug|trace"; throws ConfigError on anything else.
LogLevel ParseLogLevel(const std::string& name);

}  // namespace dropd
