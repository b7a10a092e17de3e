#include "dropd/app/run_outputs.h"

#include <spdlog/spdlog.h>

#include "dropd/core/process_resources.h"
#include "dropd/core/statistics.h"
#include "dropd/io/atomic_file_writer.h"
#include "dropd/io/ply_writer.h"
#include "dropd/io/tum_trajectory_io.h"

namespace dropd::app {
namespace {

constexpr double kMsPerSecond = 1000.0;

nlohmann::json Stats(const std::vector<double>& values) {
  if (values.empty()) return nullptr;
  return {{"median_ms", stats::Median(values)}, {"p90_ms", stats::Percentile(values, 90.0)},
          {"mean_ms", stats::Mean(values)}, {"max_ms", stats::Max(values)}};
}

nlohmann::json AteJson(const eval::AteResult& a) {
  return {{"rmse", a.rmse}, {"mean", a.mean},   {"median", a.median}, {"std", a.std},
          {"min", a.min},   {"max", a.max},     {"pairs", a.pairs},   {"scale", a.scale}};
}

}  // namespace

TrajectoryEvaluation EvaluateTrajectory(const io::Trajectory& estimate, io::SequenceReader& reader,
                                        const eval::AteOptions& options) {
  TrajectoryEvaluation evaluation;
  const auto gt_path = reader.GroundTruthPath();
  if (!gt_path) {
    evaluation.note = "the sequence has no ground truth";
    return evaluation;
  }
  try {
    evaluation.groundtruth = io::ReadTumTrajectory(*gt_path);
    eval::AteOptions se3 = options;
    se3.align = eval::AteOptions::kSe3;
    evaluation.se3 = eval::ComputeAte(evaluation.groundtruth, estimate, se3);
    eval::AteOptions sim3 = options;
    sim3.align = eval::AteOptions::kSim3;
    evaluation.sim3 = eval::ComputeAte(evaluation.groundtruth, estimate, sim3);
    evaluation.rpe = eval::ComputeRpe(evaluation.se3->matched.gt, evaluation.se3->est_aligned);
  } catch (const Error& e) {
    evaluation.note = e.what();
    spdlog::warn("no trajectory evaluation: {}", e.what());
  }
  return evaluation;
}

namespace {

// Per-frame counts of a run; unusable frames could not be read or did not fit the camera.
nlohmann::json FrameCounts(const FrameSummary& frames) {
  nlohmann::json m = {{"frames", frames.frames()},
                      {"tracked_frames", frames.tracked()},
                      {"weak_frames", frames.weak()},
                      {"lost_frames", frames.lost()},
                      {"unusable_frames", frames.unusable()},
                      {"keyframes_inserted", frames.keyframes_inserted()},
                      {"depth_frames", frames.depth_frames()}};
  if (frames.unusable() > 0) m["first_frame_error"] = frames.first_error();
  // Keypoints summed over frames: inside a class mask (and not kept), flagged by the motion check,
  // and class-masked but kept because their instance was measured static.
  m["dynamic"] = {{"dropped_by_class", frames.dropped_by_class()},
                  {"dropped_by_geometry", frames.dropped_by_geometry()},
                  {"culled_map_points", frames.culled_map_points()},
                  {"kept_static_instance", frames.kept_static_instance()},
                  {"culled_instance_points", frames.culled_instance_points()}};
  return m;
}

// Median / p90 / mean / max of every module over the frames that ran it, read back one module
// at a time from the run's timing file.
nlohmann::json TimingJson(const TimingSeries& timings) {
  nlohmann::json m = nlohmann::json::object();
  for (const std::string& k : timings.Keys()) {
    m[k == "total" ? "frontend_total" : k] = Stats(timings.Values(k));
  }
  return m;
}

// CPU time per frame, peak memory and the memory samples (rss vs frames, with the map's size).
nlohmann::json ResourcesJson(const RunResult& run) {
  const ProcessResources now = ReadProcessResources();
  nlohmann::json samples = nlohmann::json::array();
  for (const MemorySample& s : run.memory) {
    samples.push_back({{"frames", s.frames},
                       {"rss_mib", s.rss_mib},
                       {"keyframes", s.keyframes},
                       {"map_points", s.map_points}});
  }
  const double frames = static_cast<double>(run.frames.frames());
  return {{"cpu_seconds", run.cpu_seconds},
          {"cpu_ms_per_frame", frames > 0 ? kMsPerSecond * run.cpu_seconds / frames : 0.0},
          {"peak_rss_mib", now.peak_rss_mib},
          {"rss_mib", now.rss_mib},
          {"memory_samples", samples}};
}

nlohmann::json LiveJson(const LiveStats& live) {
  return {{"frames_in", live.frames_in},           {"frames_processed", live.frames_processed},
          {"frames_dropped", live.frames_dropped}, {"seconds", live.seconds},
          {"sustained_fps", live.sustained_fps},   {"input_fps", live.input_fps}};
}

}  // namespace

nlohmann::json BuildMetrics(const RunResult& run, Pipeline& pipeline, const RunConfig& config,
                            const TrajectoryEvaluation& evaluation) {
  nlohmann::json m = FrameCounts(run.frames);
  m["sequence"] = pipeline.reader().Name();
  m["keyframes"] = pipeline.slam().NumKeyFrames();
  m["map_points"] = pipeline.slam().NumMapPoints();
  m["interrupted"] = run.interrupted;
  m["wall_seconds"] = run.wall_seconds;
  m["fps"] = run.wall_seconds > 0 ? run.frames.frames() / run.wall_seconds : 0.0;
  m["resources"] = ResourcesJson(run);
  if (run.live) m["live"] = LiveJson(*run.live);
  m["timing"] = TimingJson(run.frames.timings());
  const auto mapper = pipeline.slam().local_mapper().Stats();
  m["timing"]["local_mapping_per_keyframe"] = Stats(mapper.keyframe_ms);
  m["timing"]["local_ba_per_keyframe"] = Stats(mapper.ba_ms);
  m["mapping"] = {{"triangulated_points", mapper.triangulated_points},
                  {"culled_points", mapper.culled_points},
                  {"culled_keyframes", mapper.culled_keyframes},
                  {"fused_points", mapper.fused_points}};
  slam::SlamSystem& slam = pipeline.slam();
  if (slam::LoopCloser* loop = slam.loop_closer()) {
    const auto s = loop->Stats();
    nlohmann::json events = nlohmann::json::array();
    for (const auto& e : s.loops) {
      events.push_back({{"current_keyframe", e.current_keyframe}, {"loop_keyframe", e.loop_keyframe},
                        {"inliers", e.inliers}, {"correction_m", e.correction_translation},
                        {"correction_deg", e.correction_rotation_deg}, {"merged_maps", e.merged_maps},
                        {"essential_graph_ms", e.essential_graph_ms}});
    }
    m["loop_closing"] = {{"queries", s.queries}, {"candidates_verified", s.candidates_verified},
                         {"candidates_rejected", s.candidates_rejected}, {"loops", s.loops.size()},
                         {"events", events}};
  }
  if (slam::Relocalizer* relocaliser = slam.relocalizer()) {
    m["relocalisation"] = {{"attempts", relocaliser->attempts()}, {"successes", relocaliser->successes()}};
  }
  m["frames_outside_main_map"] = slam.FramesOutsideMainMap();
  m["frames_without_sensor_depth"] = pipeline.frontend().frames_without_sensor_depth();
  m["depth_source"] = pipeline.depth_name();
  m["depth_is_sensor"] = pipeline.depth_is_sensor();
  if (evaluation.se3) {
    m["ate_se3"] = AteJson(*evaluation.se3);
    m["ate_rmse"] = evaluation.se3->rmse;
  }
  if (evaluation.sim3) m["ate_sim3"] = AteJson(*evaluation.sim3);
  if (evaluation.rpe && evaluation.rpe->pairs > 0) {
    m["rpe_trans_rmse"] = evaluation.rpe->translation.rmse;
    m["rpe_rot_rmse_deg"] = evaluation.rpe->rotation_deg.rmse;
  }
  if (!evaluation.note.empty()) m["evaluation_note"] = evaluation.note;
  m["config"] = RunConfigToJson(config);
  return m;
}

void WriteTrajectories(const std::filesystem::path& out_dir, slam::SlamSystem& slam) {
  io::WriteTumTrajectory(out_dir / "CameraTrajectory.txt", slam.CameraTrajectory());
  io::WriteTumTrajectory(out_dir / "KeyFrameTrajectory.txt", slam.KeyFrameTrajectory());
}

nlohmann::json WriteRunOutputs(const std::filesystem::path& out_dir, const RunResult& run,
                               Pipeline& pipeline, const RunConfig& config,
                               TrajectoryEvaluation* evaluation_out) {
  std::filesystem::create_directories(out_dir);
  WriteTrajectories(out_dir, pipeline.slam());
  std::vector<io::ColoredPoint> points;
  for (const auto& p : pipeline.slam().MapPoints()) points.push_back({p.position, p.color});
  io::WritePly(out_dir / "map.ply", points);
  TrajectoryEvaluation evaluation =
      EvaluateTrajectory(pipeline.slam().CameraTrajectory(), pipeline.reader(), config.eval);
  const nlohmann::json metrics = BuildMetrics(run, pipeline, config, evaluation);
  io::WriteFileAtomically(out_dir / "metrics.json", metrics.dump(2) + "\n");
  if (evaluation_out) *evaluation_out = std::move(evaluation);
  return metrics;
}

}  // namespace dropd::app
