#pragma once

// Renders a Scenario frame by frame and writes it with SequenceWriter; logs progress on stderr.

#include <filesystem>

#include "dropd/sim/scenario.h"

namespace dropd::sim {

struct GenerationStats {
  int frames = 0;
  double mean_render_ms = 0.0;  // rendering only, per frame
  double total_seconds = 0.0;   // rendering and writing
};

GenerationStats GenerateSequence(Scenario* scenario, const std::filesystem::path& out_dir,
                                 bool overwrite);

}  // namespace dropd::sim
