// `dropd vocab train`: trains a place-recognition vocabulary (slam/vocabulary.h) on the ORB
// descriptors of a TUM RGB-D folder, a folder of images or a video, optionally mixed with generated
// textures, and writes it atomically. A summary goes to stdout, progress to stderr.

#include <spdlog/spdlog.h>

#include <iomanip>
#include <iostream>
#include <memory>
#include <string>

#include "dropd/app/commands.h"
#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"
#include "dropd/slam/texture_generator.h"
#include "dropd/slam/vocabulary_trainer.h"

namespace dropd::app {
namespace {

struct VocabTrainArgs {
  std::string images;
  std::string out = "vocabulary.dvoc";
  int k = 10;
  int levels = 5;
  std::size_t max_images = 0;  // 0 = every frame
  int synthetic = 0;
  int features = 1000;
  uint32_t seed = 1;
};

int RunVocabTrain(const VocabTrainArgs& args) {
  // The CLI names its own flags in errors rather than the library's config keys.
  if (args.k < 2 || args.k > 255) throw ConfigError("--k", "must be in [2, 255]");
  if (args.levels < 1 || args.levels > 10) throw ConfigError("--levels", "must be in [1, 10]");
  if (args.features < 1) throw ConfigError("--features", "must be >= 1");
  slam::VocabularyOptions options;
  options.branching = args.k;
  options.levels = args.levels;
  options.seed = args.seed;
  if (args.images.empty() && args.synthetic <= 0) {
    throw ConfigError("--images", "give a sequence to train on, or --synthetic N textures");
  }
  slam::VocabularyTrainerOptions trainer_options;
  trainer_options.features_per_image = args.features;
  slam::VocabularyTrainer trainer(trainer_options);
  Stopwatch collect;
  if (!args.images.empty()) trainer.AddSequence(args.images, args.max_images);
  const slam::TextureGeneratorOptions textures;
  for (int i = 0; i < args.synthetic; ++i) {
    trainer.AddImage(slam::GenerateTexture(args.seed, static_cast<std::size_t>(i), textures));
  }
  if (trainer.NumDescriptors() == 0) throw InputError(args.images, "no ORB descriptor found");
  const double collect_s = collect.ElapsedSeconds();
  Stopwatch train;
  const slam::Vocabulary vocabulary = trainer.Train(options);
  const double train_s = train.ElapsedSeconds();
  vocabulary.Save(args.out);
  std::cout << "vocabulary:  " << args.out << "\n"
            << "images:      " << trainer.NumDocuments() << "\n"
            << "descriptors: " << trainer.NumDescriptors() << "\n"
            << "tree:        k=" << vocabulary.branching() << " L=" << vocabulary.levels() << ", "
            << vocabulary.NumNodes() << " nodes, " << vocabulary.NumWords() << " words\n"
            << std::fixed << std::setprecision(2) << "time:        " << collect_s
            << " s descriptors, " << train_s << " s training" << std::endl;
  return 0;
}

}  // namespace

void AddVocabCommand(CLI::App& app, CommandRunner* runner) {
  auto* vocab = app.add_subcommand("vocab", "Place-recognition vocabulary tools");
  vocab->require_subcommand(1);
  auto args = std::make_shared<VocabTrainArgs>();
  auto* train = vocab->add_subcommand(
      "train", "Train a bag-of-words vocabulary on the ORB descriptors of a sequence");
  train->add_option("--images", args->images,
                    "TUM RGB-D folder, folder of images or video to train on");
  train->add_option("--out", args->out, "Vocabulary file to write")->capture_default_str();
  train->add_option("--k", args->k, "Branching factor of the tree")->capture_default_str();
  train->add_option("--levels", args->levels, "Depth of the tree")->capture_default_str();
  train
      ->add_option("--max-images", args->max_images, "Use at most N evenly spaced frames (0 = all)")
      ->capture_default_str();
  train->add_option("--synthetic", args->synthetic, "Add N generated texture images")
      ->capture_default_str();
  train->add_option("--features", args->features, "ORB features per image")->capture_default_str();
  train->add_option("--seed", args->seed, "Seed of the clustering and the textures")
      ->capture_default_str();
  train->callback([runner, args] { *runner = [args] { return RunVocabTrain(*args); }; });
}

}  // namespace dropd::app
