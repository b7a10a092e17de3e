#pragma once

// Shared by the config tests: a YAML text that LoadRunConfig must reject, naming the key.

#include <gtest/gtest.h>

#include <string>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/system/run_config.h"

namespace dropd::app {

// Writes `yaml` to a scratch file and expects LoadRunConfig to throw a ConfigError for `key`.
inline void ExpectConfigErrorFor(const std::string& yaml, const std::string& key) {
  const auto path = dropd::testing::WriteFile(dropd::testing::ScratchDir() / "bad.yaml", yaml);
  try {
    LoadRunConfig(path.string());
    ADD_FAILURE() << "accepted: " << yaml;
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.key(), key) << e.what();
  }
}

}  // namespace dropd::app
