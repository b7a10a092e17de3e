#include "dropd/app/run_job.h"

#include <memory>

#include "dropd/app/frames_csv_writer.h"
#include "dropd/app/interrupt_handler.h"
#include "dropd/app/progress_bar.h"
#include "dropd/app/report_writer.h"
#include "dropd/app/run_outputs.h"
#include "dropd/app/run_session.h"
#include "dropd/viewer/live_viewer.h"

namespace dropd::app {
namespace {

// How many frames RunSession will see, if the sequence knows its length.
std::optional<std::size_t> ExpectedFrames(Pipeline& pipeline, const RunConfig& config) {
  std::optional<std::size_t> total = pipeline.reader().NumFrames();
  if (!total) return std::nullopt;
  std::size_t n = *total > config.start_frame ? *total - config.start_frame : 0;
  if (config.max_frames > 0) n = std::min(n, config.max_frames);
  return n;
}

}  // namespace

RunJobResult RunToFolder(const RunConfig& config, const RunJobOptions& options) {
  Pipeline pipeline(config);
  const std::filesystem::path& out_dir = options.out_dir;
  std::filesystem::create_directories(out_dir);
  ProgressBar progress(options.progress_label);
  RunHooks hooks;
  if (options.handle_interrupt) hooks.stop = InstallInterruptHandler();
  hooks.progress = [&](std::size_t done, std::optional<std::size_t> total) {
    progress.Update(done, total);
  };
  hooks.periodic = [&] { WriteTrajectories(out_dir, pipeline.slam()); };
  std::unique_ptr<ReportFrameSampler> sampler;
  if (options.report) {
    sampler = std::make_unique<ReportFrameSampler>(ExpectedFrames(pipeline, config),
                                                   options.report_frames);
    hooks.inspect = [&](const frontend::FeatureFrame& f, const io::InputFrame& in,
                        const slam::TrackingResult& r) {
      sampler->Offer(f, in, r.dropped_by_geometry, r.kept_instance_keypoints);
    };
  }
  if (options.viewer != nullptr) {
    hooks.tracked = [&](const frontend::FeatureFrame& f, const slam::TrackingResult& r) {
      options.viewer->Offer(f, r, pipeline.slam());
    };
  }
  // Streamed while the run goes: the rows never pile up in memory and survive a crash.
  FramesCsvWriter frames_csv(out_dir / "frames.csv");
  hooks.logged = [&](const FrameLog& frame) { frames_csv.Append(frame); };
  const RunResult run = RunSession(pipeline, config, hooks);
  frames_csv.Finish();
  if (options.viewer != nullptr) options.viewer->PublishFinal(pipeline.slam());
  progress.Finish();
  RunJobResult result;
  result.interrupted = run.interrupted;
  result.metrics = WriteRunOutputs(out_dir, run, pipeline, config);
  if (options.save_map) pipeline.slam().SaveMap(*options.save_map);
  if (options.report) {
    ReportInputs inputs = LoadReportInputs(out_dir, pipeline.reader().GroundTruthPath(),
                                           /*look_up_dataset=*/false);
    inputs.images = sampler->images();
    result.report = WriteReport(out_dir, inputs);
  }
  return result;
}

}  // namespace dropd::app
