#include "dropd/slam/vocabulary_cache.h"

#include <spdlog/spdlog.h>
#include <opencv2/imgcodecs.hpp>

#include <cstdlib>
#include <cstring>
#include <sstream>

#include "dropd/core/errors.h"
#include "dropd/core/stopwatch.h"

namespace dropd::slam {
namespace {

// Bump when the texture generator or the training recipe changes what gets built.
constexpr uint32_t kRecipeVersion = 1;

// 64-bit FNV-1a: a stable fingerprint of the cache key (not a security hash).
class Fnv1a {
 public:
  void Add(const void* data, std::size_t size) {
    const auto* bytes = static_cast<const unsigned char*>(data);
    for (std::size_t i = 0; i < size; ++i) hash_ = (hash_ ^ bytes[i]) * kPrime;
  }
  template <typename T>
  void Add(const T& value) {
    Add(&value, sizeof(T));
  }
  void AddString(const std::string& s) {
    Add(s.size());
    Add(s.data(), s.size());
  }
  uint64_t hash() const { return hash_; }

 private:
  static constexpr uint64_t kPrime = 0x100000001B3ull;
  uint64_t hash_ = 0xCBF29CE484222325ull;
};

std::vector<std::filesystem::path> SelectTrainingImages(const VocabularyCacheOptions& o) {
  const auto& all = o.training_images;
  if (o.max_training_images == 0 || all.size() <= o.max_training_images) return all;
  std::vector<std::filesystem::path> selected;
  for (std::size_t i = 0; i < o.max_training_images; ++i) {
    selected.push_back(all[i * all.size() / o.max_training_images]);
  }
  return selected;
}

Vocabulary Build(const VocabularyCacheOptions& o) {
  Stopwatch watch;
  VocabularyTrainer trainer(o.trainer);
  std::size_t images = 0;
  for (const auto& path : SelectTrainingImages(o)) {
    const cv::Mat image = cv::imread(path.string(), cv::IMREAD_GRAYSCALE);
    if (image.empty()) {
      spdlog::warn("vocabulary: cannot read training image {}, skipped", path.string());
      continue;
    }
    images += trainer.AddImage(image) > 0;
  }
  for (int i = 0; i < o.synthetic_images; ++i) {
    trainer.AddImage(GenerateTexture(o.synthetic_seed, static_cast<std::size_t>(i), o.textures));
  }
  if (trainer.NumDescriptors() == 0) {
    throw InputError("",
                     "no data to train a vocabulary on: no readable training image and no "
                     "synthetic images");
  }
  spdlog::info(
      "vocabulary: training on {} descriptors from {} images and {} generated textures "
      "(collected in {:.1f} s)",
      trainer.NumDescriptors(), images, o.synthetic_images, watch.ElapsedSeconds());
  return trainer.Train(o.vocabulary);
}

}  // namespace

void VocabularyCacheOptions::Check() const {
  if (synthetic_images < 0) throw ConfigError("vocabulary.synthetic_images", "must be >= 0");
  vocabulary.Check();
  trainer.Check();
  textures.Check();
}

std::optional<std::filesystem::path> DefaultCacheDir() {
  const auto env = [](const char* name) -> std::optional<std::filesystem::path> {
    const char* value = std::getenv(name);
    if (value == nullptr || *value == '\0') return std::nullopt;
    return std::filesystem::path(value);
  };
  if (auto dir = env("DROPD_CACHE")) return dir;
  if (auto dir = env("XDG_CACHE_HOME")) return *dir / "dropd";
  if (auto dir = env("HOME")) return *dir / ".cache" / "dropd";
  return std::nullopt;
}

std::string CachedVocabularyFileName(const VocabularyCacheOptions& o) {
  Fnv1a key;
  key.Add(kRecipeVersion);
  key.Add(Vocabulary::kFormatVersion);
  key.Add(o.vocabulary.max_iterations);
  key.Add(o.vocabulary.seed);
  key.Add(o.trainer.features_per_image);
  key.Add(o.trainer.scale_factor);
  key.Add(o.trainer.pyramid_levels);
  key.Add(o.trainer.fast_threshold);
  key.Add(o.synthetic_images);
  key.Add(o.synthetic_seed);
  const TextureGeneratorOptions& t = o.textures;
  for (int v : {t.width, t.height, t.noise_octaves, t.min_shapes, t.max_shapes, t.min_glyph_runs,
                t.max_glyph_runs}) {
    key.Add(v);
  }
  for (double v : {t.max_rotation_deg, t.min_zoom, t.max_zoom, t.max_blur_sigma, t.noise_sigma})
    key.Add(v);
  for (const auto& path : SelectTrainingImages(o)) {
    std::error_code ec;
    key.AddString(std::filesystem::absolute(path, ec).lexically_normal().string());
    const auto size = std::filesystem::file_size(path, ec);
    key.Add(ec ? uint64_t{0} : static_cast<uint64_t>(size));
  }
  std::ostringstream name;
  name << "vocabulary_k" << o.vocabulary.branching << "_L" << o.vocabulary.levels << "_" << std::hex
       << key.hash() << ".dvoc";
  return name.str();
}

Vocabulary LoadOrBuildDefaultVocabulary(const VocabularyCacheOptions& options) {
  options.Check();
  if (!options.explicit_path.empty()) {
    Vocabulary vocabulary = Vocabulary::Load(options.explicit_path);
    spdlog::info("vocabulary: {} words from {}", vocabulary.NumWords(),
                 options.explicit_path.string());
    return vocabulary;
  }
  const auto dir = options.cache_dir.empty() ? DefaultCacheDir() : std::optional(options.cache_dir);
  const auto file = dir ? std::optional(*dir / CachedVocabularyFileName(options)) : std::nullopt;
  std::error_code ec;
  if (file && std::filesystem::exists(*file, ec)) {
    try {
      Vocabulary vocabulary = Vocabulary::Load(*file);
      spdlog::info("vocabulary: {} words from cache {}", vocabulary.NumWords(), file->string());
      return vocabulary;
    } catch (const InputError& e) {
      spdlog::warn("vocabulary: cached file unusable, rebuilding it: {}", e.what());
    }
  }
  Vocabulary vocabulary = Build(options);
  if (file && options.write_cache) {
    try {
      std::filesystem::create_directories(*dir, ec);
      vocabulary.Save(*file);
      spdlog::info("vocabulary: cached in {}", file->string());
    } catch (const InputError& e) {
      spdlog::warn("vocabulary: could not cache it: {}", e.what());
    }
  }
  return vocabulary;
}

}  // namespace dropd::slam
