#pragma once

// `dropd bench suite`: a named suite of synthetic sequences, generated once into a cache folder
// and then run through `dropd run` (the TUM benchmark's planning and BatchRunner), with a table of
// ATE (se3 and sim3) per sequence. The suite "structured" is the photo_* scenarios
// (sim/photo_scenarios.h): real photographs as textures, where monocular depth networks are
// wrong in shape and not only in scale (issue 11). Pure functions apart from the generation, so
// the planning and formatting are tested without running anything.

#include <cstdint>
#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>
#include <vector>

#include "dropd/app/tum_benchmark.h"
#include "dropd/sim/photo_library.h"

namespace dropd::app {

struct SuiteOptions {
  std::string name = "structured";             // the suite (SuiteNames())
  std::string depth = "simulated:structured";  // exact (= the rendered depth) or a --depth source
  std::string keypoints = "orb";               // --keypoints of every run
  std::string masks = "gt";                    // --masks of every run (rendered masks)
  int runs = 1;                                // runs per sequence (median ATE)
  int jobs = 1;                                // runs at the same time
  int frames = 0;                              // frames per sequence; 0 = the scenarios' defaults
  int width = 640;                             // rendered size
  int height = 480;
  std::uint64_t seed = 1;  // scene and motion seed of every sequence
  std::filesystem::path photo_dir = sim::kDefaultPhotoDir;  // sim.photo_dir
  std::vector<std::string> extra_args;                      // passed to every `dropd run`
  std::filesystem::path config_file;  // base YAML of every run (--config); empty = defaults
  std::optional<int> features;        // --features of every run; nullopt = the config's budget

  // ConfigError naming the flag.
  void Check() const;
  // The --depth value handed to `dropd run` ("exact" -> "sensor": the exact rendered depth).
  std::string RunDepth() const;
};

std::vector<std::string> SuiteNames();
// The scenarios of a suite, in table order; ConfigError for an unknown suite.
std::vector<std::string> SuiteScenarios(const std::string& suite);

// Renders the suite's sequences into <out>/sequences/<scenario> unless a folder there already
// holds one made with the same scenario, frames, size and seed (its suite_sequence.json says so);
// a re-rendered sequence's earlier runs (<out>/runs/<scenario>) are removed, so resuming never
// reports runs on other frames. Returns the sequences in table order.
SequenceScan PrepareSuiteSequences(const SuiteOptions& options, const std::filesystem::path& out);

// The bench options (one configuration) of a suite run.
BenchOptions SuiteBenchOptions(const SuiteOptions& options);

// results.md: one row per sequence (frames, ATE se3 and sim3, sim3 scale, FPS).
std::string FormatSuiteMarkdown(const SequenceScan& scan, const SuiteOptions& options,
                                const BenchResults& results);
nlohmann::json SuiteResultsToJson(const SequenceScan& scan, const SuiteOptions& options,
                                  const BenchResults& results);

}  // namespace dropd::app
