#pragma once

// Where the place-recognition vocabulary comes from when the user names none. DropD ships no
// vocabulary file (nothing downloaded, nothing bundled): it loads one from an explicit path, else
// from the cache folder, else trains one from the data at hand - a list of training images (e.g.
// frames of the sequence being processed) plus procedurally generated textures, so a vocabulary
// exists with no data at all - and caches it for the next run.
//
// The cache file name carries a fingerprint of everything that shapes the vocabulary (tree
// options, ORB settings, texture settings, the training images' paths and sizes), so a run with the
// same inputs always gets the same vocabulary and a different set never silently reuses another's.

#include <filesystem>
#include <optional>
#include <vector>

#include "dropd/slam/texture_generator.h"
#include "dropd/slam/vocabulary.h"
#include "dropd/slam/vocabulary_trainer.h"

namespace dropd::slam {

struct VocabularyCacheOptions {
  std::filesystem::path explicit_path;  // if set, the vocabulary is loaded from here or it fails
  std::filesystem::path cache_dir;      // empty: DefaultCacheDir()
  std::vector<std::filesystem::path> training_images;  // data at hand; unreadable ones skipped
  std::size_t max_training_images = 200;               // evenly spaced subset of training_images
  int synthetic_images = 150;  // generated textures added to the training set
  uint32_t synthetic_seed = 7;
  bool write_cache = true;
  VocabularyOptions vocabulary;
  VocabularyTrainerOptions trainer;
  TextureGeneratorOptions textures;

  void Check() const;
};

// $DROPD_CACHE, else $XDG_CACHE_HOME/dropd, else $HOME/.cache/dropd; nullopt when none is set.
std::optional<std::filesystem::path> DefaultCacheDir();

// File name (inside the cache folder) of the vocabulary these options would build.
std::string CachedVocabularyFileName(const VocabularyCacheOptions& options);

// Throws InputError when explicit_path is set but cannot be loaded, or when there is nothing to
// train on (no readable training image and synthetic_images == 0). A damaged cache file is
// rebuilt; a cache folder that cannot be written only costs a warning.
Vocabulary LoadOrBuildDefaultVocabulary(const VocabularyCacheOptions& options);

}  // namespace dropd::slam
