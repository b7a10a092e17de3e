#pragma once

// The HTML report of one run: a single self-contained file (inline SVG charts and base64-embedded
// JPEG pictures; no scripts, fonts or network references) that a person can open anywhere or
// attach to a CI log. It shows the headline metrics, the estimated trajectory against the aligned
// ground truth (top view x-y and side view x-z), the ATE over time, the tracking state over time,
// per-module timings (table and chart), a few frames with keypoints, dynamic masks and depth, and
// the run's configuration. docs/report.md describes it.

#include <filesystem>
#include <string>

#include "dropd/app/report_inputs.h"

namespace dropd::app {

// The whole document. Never throws for missing parts: a section without data says so.
std::string BuildReportHtml(const ReportInputs& inputs);

// Writes run_dir/report.html atomically and returns its path.
std::filesystem::path WriteReport(const std::filesystem::path& run_dir, const ReportInputs& inputs);

}  // namespace dropd::app
