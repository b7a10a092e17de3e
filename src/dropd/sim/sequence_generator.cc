#include "dropd/sim/sequence_generator.h"

#include <spdlog/spdlog.h>

#include <opencv2/imgproc.hpp>

#include "dropd/core/stopwatch.h"
#include "dropd/sim/photo_scenarios.h"
#include "dropd/sim/seeding.h"
#include "dropd/sim/sequence_writer.h"

namespace dropd::sim {
namespace {
constexpr int kProgressEvery = 50;  // frames between progress lines
// Blur of a dropped-out frame: wide enough that no corner detector finds structure, like a
// camera swung hard or held against a surface.
constexpr double kDropoutBlurSigmaPx = 15.0;

void DegradeImage(FrameDropout mode, cv::Mat* image) {
  if (mode == FrameDropout::kBlank) {
    image->setTo(cv::mean(*image));
  } else {
    cv::GaussianBlur(*image, *image, cv::Size(), kDropoutBlurSigmaPx);
  }
}
}  // namespace

GenerationStats GenerateSequence(Scenario* scenario, const std::filesystem::path& out_dir,
                                 bool overwrite) {
  SequenceWriter::Options writer_options;
  writer_options.overwrite = overwrite;
  writer_options.photo_masks = IsPhotoScenario(scenario->name);
  SequenceWriter writer(out_dir, writer_options);
  Renderer renderer(scenario->camera, scenario->render);
  GenerationStats stats;
  Stopwatch total;
  double render_ms = 0.0;
  const double interval = 1.0 / scenario->fps;
  for (int i = 0; i < scenario->num_frames; ++i) {
    const double t = scenario->FrameTime(i);
    Stopwatch render;
    RenderedFrame frame =
        renderer.Render(scenario->scene, *scenario->motion, t, interval,
                        MixSeed(scenario->seed, static_cast<std::uint64_t>(i)));
    render_ms += render.ElapsedMs();
    if (scenario->DroppedOut(i)) DegradeImage(scenario->dropout_mode, &frame.image);
    writer.WriteFrame(scenario->TimestampOf(i), frame, scenario->motion->PoseAt(t));
    if ((i + 1) % kProgressEvery == 0 || i + 1 == scenario->num_frames) {
      spdlog::info("sim {}: frame {}/{} ({:.1f} ms render/frame)", scenario->name, i + 1,
                   scenario->num_frames, render_ms / (i + 1));
    }
  }
  writer.Finish(scenario->camera, scenario->fps, scenario->scene.instances());
  stats.frames = scenario->num_frames;
  stats.mean_render_ms = stats.frames > 0 ? render_ms / stats.frames : 0.0;
  stats.total_seconds = total.ElapsedSeconds();
  return stats;
}

}  // namespace dropd::sim
