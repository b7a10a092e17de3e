#include "dropd/core/logging.h"

#include <spdlog/sinks/stdout_color_sinks.h>

#include "dropd/core/errors.h"

namespace dropd {

void SetupLogging(LogLevel level) {
  auto logger = spdlog::get("dropd");
  if (!logger) logger = spdlog::stderr_color_mt("dropd");
  logger->set_pattern("[%H:%M:%S.%e] [%^%l%$] %v");
  switch (level) {
    case LogLevel::kQuiet:
      logger->set_level(spdlog::level::warn);
      break;
    case LogLevel::kNormal:
      logger->set_level(spdlog::level::info);
      break;
    case LogLevel::kVerbose:
      logger->set_level(spdlog::level::debug);
      break;
    case LogLevel::kTrace:
      logger->set_level(spdlog::level::trace);
      break;
  }
  spdlog::set_default_logger(logger);
}

LogLevel ParseLogLevel(const std::string& name) {
  if (name == "quiet") return LogLevel::kQuiet;
  if (name == "info") return LogLevel::kNormal;
  if (name == "debug") return LogLevel::kVerbose;
  if (name == "trace") return LogLevel::kTrace;
  throw ConfigError("log_level", "expected quiet|info|debug|trace, got '" + name + "'");
}

}  // namespace dropd
