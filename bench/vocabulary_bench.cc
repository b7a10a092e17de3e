// vocabulary_bench: cost of the place-recognition vocabulary (slam/vocabulary.h): ORB descriptor
// collection per image, training time of the k-majority tree, and per-image transform (BowVector
// and FeatureVector of 1000 descriptors) and scoring latency. Training images are evenly spaced
// frames of a TUM clip (default: the fr1/xyz clip under DROPD_DATA) topped up with generated
// textures. Results go to stdout as Markdown (recorded in docs/benchmarks.md).
//
//   vocabulary_bench [--images DIR] [--max-images 200] [--synthetic 0] [--k 10] [--levels 5]
//                    [--repeat 2000]

#include <spdlog/spdlog.h>
#include <CLI/CLI.hpp>

#include <cstdio>
#include <ctime>

#include "dropd/core/resource_paths.h"
#include "dropd/core/statistics.h"
#include "dropd/core/stopwatch.h"
#include "dropd/slam/texture_generator.h"
#include "dropd/slam/vocabulary_trainer.h"

namespace {

using dropd::Stopwatch;
namespace slam = dropd::slam;

struct Args {
  std::string images;
  std::size_t max_images = 200;
  int synthetic = 0;
  int k = 10;
  int levels = 5;
  int repeat = 2000;
};

// CPU time of the calling thread: on a shared machine wall time also counts the time other
// processes held the core, CPU time only the work itself.
double ThreadCpuMs() {
  timespec t{};
  clock_gettime(CLOCK_THREAD_CPUTIME_ID, &t);
  return t.tv_sec * 1e3 + t.tv_nsec * 1e-6;
}

struct Timings {
  std::vector<double> wall_ms;
  std::vector<double> cpu_ms;
};

template <typename F>
Timings TimeMs(int repeat, F&& f) {
  Timings t;
  for (int i = 0; i < repeat; ++i) {
    Stopwatch watch;
    const double cpu = ThreadCpuMs();
    f(i);
    t.cpu_ms.push_back(ThreadCpuMs() - cpu);
    t.wall_ms.push_back(watch.ElapsedMs());
  }
  return t;
}

void Row(const char* name, const Timings& t) {
  std::printf("| %s | %.3f | %.3f | %.3f | %.3f |\n", name, dropd::stats::Median(t.wall_ms),
              dropd::stats::Percentile(t.wall_ms, 90.0), dropd::stats::Median(t.cpu_ms),
              dropd::stats::Percentile(t.cpu_ms, 90.0));
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"Vocabulary training and transform cost"};
  Args args;
  auto* images = app.add_option("--images", args.images, "TUM folder / image folder / video");
  app.add_option("--max-images", args.max_images, "Evenly spaced frames to train on");
  app.add_option("--synthetic", args.synthetic, "Generated textures added to the training set");
  app.add_option("--k", args.k, "Branching factor");
  app.add_option("--levels", args.levels, "Depth");
  app.add_option("--repeat", args.repeat, "Transforms timed");
  CLI11_PARSE(app, argc, argv);
  spdlog::set_level(spdlog::level::warn);
  if (images->count() == 0) {  // `--images ""` means: generated textures only
    if (const auto clip = dropd::FindData(dropd::kTumFr1XyzClip)) args.images = clip->string();
  }

  slam::VocabularyTrainer trainer;
  Stopwatch collect;
  std::size_t real = 0;
  if (!args.images.empty()) real = trainer.AddSequence(args.images, args.max_images);
  const slam::TextureGeneratorOptions textures;
  std::vector<double> generate_ms;
  for (int i = 0; i < args.synthetic; ++i) {
    Stopwatch g;
    const cv::Mat image = slam::GenerateTexture(1, static_cast<std::size_t>(i), textures);
    generate_ms.push_back(g.ElapsedMs());
    trainer.AddImage(image);
  }
  const double collect_s = collect.ElapsedSeconds();
  if (trainer.NumDescriptors() == 0) {
    std::fprintf(stderr, "no training data: pass --images or --synthetic\n");
    return 2;
  }
  slam::VocabularyOptions options;
  options.branching = args.k;
  options.levels = args.levels;
  Stopwatch train;
  const double train_cpu = ThreadCpuMs();
  const slam::Vocabulary vocabulary = trainer.Train(options);
  const double train_cpu_s = (ThreadCpuMs() - train_cpu) * 1e-3;
  const double train_s = train.ElapsedSeconds();

  std::printf("training set: %zu images (%zu real, %d generated), %zu descriptors\n\n",
              trainer.NumDocuments(), real, args.synthetic, trainer.NumDescriptors());
  std::printf("| step | value |\n|---|---|\n");
  std::printf("| ORB descriptors (+ texture generation), all images | %.2f s |\n", collect_s);
  if (!generate_ms.empty()) {
    std::printf("| texture generation per image (median) | %.2f ms |\n",
                dropd::stats::Median(generate_ms));
  }
  std::printf("| training k=%d L=%d | %.2f s wall, %.2f s CPU |\n", args.k, args.levels, train_s,
              train_cpu_s);
  std::printf("| tree | %zu nodes, %zu words |\n\n", vocabulary.NumNodes(), vocabulary.NumWords());

  // Transform every training image in turn, 1000 descriptors each (what tracking produces).
  const auto& docs = trainer.documents();
  std::vector<slam::BowVector> bows(docs.size());
  std::printf(
      "| per image (%d runs) | wall median ms | wall p90 ms | CPU median ms | CPU p90 ms |\n"
      "|---|---|---|---|---|\n",
      args.repeat);
  Row("Transform -> BowVector", TimeMs(args.repeat, [&](int i) {
        bows[i % docs.size()] = vocabulary.Transform(docs[i % docs.size()]);
      }));
  slam::BowVector bow;
  slam::FeatureVector features;
  Row("Transform -> BowVector + FeatureVector (levels_up 3)", TimeMs(args.repeat, [&](int i) {
        vocabulary.Transform(docs[i % docs.size()], 3, &bow, &features);
      }));
  double sink = 0.0;
  Row("BowScore of two images", TimeMs(args.repeat, [&](int i) {
        sink += slam::BowScore(bows[i % docs.size()], bows[(i + 7) % docs.size()]);
      }));
  std::printf("\n(descriptors per image: median %.0f; score checksum %.3f)\n",
              dropd::stats::Median([&] {
                std::vector<double> n;
                for (const auto& d : docs) n.push_back(static_cast<double>(d.size()));
                return n;
              }()),
              sink);
  return 0;
}
