// Render cost of the simulator (docs/benchmarks.md, "Simulator"): scene build time and per-frame
// render time (wall and thread CPU) for several scenarios at a given size. One core: the renderer
// is single-threaded. Writing PNGs is not included (see `dropd sim` logs for end-to-end times).
//
//   sim_render_bench [--size 640x480] [--frames 100] [--scenario static_room ...]

#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>
#include <string>
#include <vector>

#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/seeding.h"

namespace {

double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Simulator render benchmark"};
  std::string size = "640x480";
  int frames = 100;
  std::vector<std::string> scenarios = {"static_room", "walking_people", "low_texture",
                                        "fast_motion"};
  bool antialias = true;
  app.add_option("--size", size, "WIDTHxHEIGHT")->capture_default_str();
  app.add_option("--frames", frames, "Frames per scenario")->capture_default_str();
  app.add_option("--scenario", scenarios, "Scenarios to render");
  app.add_option("--antialias", antialias, "2x2 supersampling at edges")->capture_default_str();
  CLI11_PARSE(app, argc, argv);
  int width = 0, height = 0;
  if (std::sscanf(size.c_str(), "%dx%d", &width, &height) != 2) {
    std::fprintf(stderr, "bad --size '%s'\n", size.c_str());
    return 2;
  }
  std::printf("| scenario | size | build s | render ms median | p90 | mean | CPU ms mean |\n");
  std::printf("|---|---|---|---|---|---|---|\n");
  for (const std::string& name : scenarios) {
    dropd::sim::ScenarioOptions options;
    options.name = name;
    options.width = width;
    options.height = height;
    options.frames = frames;
    dropd::Stopwatch build;
    dropd::sim::Scenario s = dropd::sim::MakeScenario(options);
    const double build_s = build.ElapsedSeconds();
    s.render.antialias = antialias;
    dropd::sim::Renderer renderer(s.camera, s.render);
    std::vector<double> wall, cpu;
    for (int i = 0; i < s.num_frames; ++i) {
      const double c0 = ThreadCpuMs();
      dropd::Stopwatch watch;
      const auto frame = renderer.Render(s.scene, *s.motion, s.FrameTime(i), 1.0 / s.fps,
                                         dropd::sim::MixSeed(s.seed, i));
      wall.push_back(watch.ElapsedMs());
      cpu.push_back(ThreadCpuMs() - c0);
      if (frame.image.empty()) return 1;
    }
    std::printf("| %s | %dx%d | %.2f | %.1f | %.1f | %.1f | %.1f |\n", name.c_str(), width, height,
                build_s, dropd::stats::Median(wall), dropd::stats::Percentile(wall, 90),
                dropd::stats::Mean(wall), dropd::stats::Mean(cpu));
  }
  return 0;
}
