#pragma once

// What a run leaves behind in its output folder: CameraTrajectory.txt (every tracked frame, TUM),
// KeyFrameTrajectory.txt, map.ply (coloured map points) and metrics.json (counts, timing
// statistics, FPS and, with ground truth, ATE/RPE). frames.csv (per-frame states and timings) is
// not written here: FramesCsvWriter streams it while the run goes (run_job.cc).

#include <filesystem>
#include <nlohmann/json.hpp>
#include <optional>

#include "dropd/app/pipeline.h"
#include "dropd/app/run_session.h"
#include "dropd/eval/ate.h"
#include "dropd/eval/rpe.h"

namespace dropd::app {

struct TrajectoryEvaluation {
  std::optional<eval::AteResult> se3;
  std::optional<eval::AteResult> sim3;
  std::optional<eval::RpeResult> rpe;
  io::Trajectory groundtruth;
  std::string note;  // why there is no evaluation, if there is none
};

// ATE (se3 and sim3) and RPE against the sequence's ground truth, if it has one and the
// trajectories overlap; problems end up in `note` instead of failing the run.
TrajectoryEvaluation EvaluateTrajectory(const io::Trajectory& estimate, io::SequenceReader& reader,
                                        const eval::AteOptions& options);

nlohmann::json BuildMetrics(const RunResult& run, Pipeline& pipeline, const RunConfig& config,
                            const TrajectoryEvaluation& evaluation);

// Trajectories only (cheap; used for the periodic flush and on interruption).
void WriteTrajectories(const std::filesystem::path& out_dir, slam::SlamSystem& slam);
// Everything but frames.csv. Creates out_dir. Returns the metrics that were written.
nlohmann::json WriteRunOutputs(const std::filesystem::path& out_dir, const RunResult& run,
                               Pipeline& pipeline, const RunConfig& config,
                               TrajectoryEvaluation* evaluation_out = nullptr);

}  // namespace dropd::app
