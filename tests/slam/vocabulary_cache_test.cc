#include "dropd/slam/vocabulary_cache.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>

#include <cstdlib>

#include "binary_file_test_util.h"
#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"

namespace dropd::slam {
namespace {

using ::testing::HasSubstr;

// Small enough that a build takes a fraction of a second.
VocabularyCacheOptions SmallCache(const std::filesystem::path& dir) {
  VocabularyCacheOptions o;
  o.cache_dir = dir;
  o.synthetic_images = 4;
  o.vocabulary.branching = 6;
  o.vocabulary.levels = 3;
  o.trainer.features_per_image = 300;
  return o;
}

TEST(TextureGeneratorTest, ImagesAreDeterministicDistinctAndRichInCorners) {
  const TextureGeneratorOptions options;
  const cv::Mat a = GenerateTexture(1, 0, options);
  ASSERT_EQ(a.type(), CV_8UC1);
  ASSERT_EQ(a.cols, options.width);
  ASSERT_EQ(a.rows, options.height);
  EXPECT_EQ(cv::norm(a, GenerateTexture(1, 0, options), cv::NORM_INF), 0.0);
  EXPECT_GT(cv::norm(a, GenerateTexture(1, 1, options), cv::NORM_L1) / a.total(), 10.0);
  EXPECT_GT(cv::norm(a, GenerateTexture(2, 0, options), cv::NORM_L1) / a.total(), 10.0);
  VocabularyTrainer trainer;  // 1000 ORB features per image
  for (std::size_t i = 0; i < 5; ++i)
    EXPECT_GT(trainer.AddImage(GenerateTexture(1, i, options)), 800u);
}

TEST(VocabularyCacheTest, BuildsOnceThenLoadsFromTheCache) {
  const auto dir = testing::ScratchDir() / "cache";
  const VocabularyCacheOptions options = SmallCache(dir);
  const Vocabulary built = LoadOrBuildDefaultVocabulary(options);
  EXPECT_GT(built.NumWords(), 50u);
  const auto file = dir / CachedVocabularyFileName(options);
  ASSERT_TRUE(std::filesystem::exists(file));
  EXPECT_TRUE(Vocabulary::Load(file) == built);
  // Plant a different vocabulary under the cached name: it must be what the next call returns.
  VocabularyCacheOptions other = options;
  other.vocabulary.seed = 77;
  other.write_cache = false;
  other.cache_dir = dir / "unused";
  const Vocabulary planted = LoadOrBuildDefaultVocabulary(other);
  ASSERT_FALSE(planted == built);
  planted.Save(file);
  EXPECT_TRUE(LoadOrBuildDefaultVocabulary(options) == planted);
  EXPECT_FALSE(std::filesystem::exists(other.cache_dir));
}

TEST(VocabularyCacheTest, DamagedCacheFileIsRebuilt) {
  const auto dir = testing::ScratchDir();
  const VocabularyCacheOptions options = SmallCache(dir);
  const Vocabulary built = LoadOrBuildDefaultVocabulary(options);
  const auto file = dir / CachedVocabularyFileName(options);
  std::string bytes = testing::ReadBytes(file);
  testing::WriteBytes(file, bytes.substr(0, bytes.size() / 2));
  EXPECT_TRUE(LoadOrBuildDefaultVocabulary(options) == built);
  EXPECT_TRUE(Vocabulary::Load(file) == built);  // and the cache is whole again
}

TEST(VocabularyCacheTest, ExplicitPathMustLoad) {
  const auto dir = testing::ScratchDir();
  VocabularyCacheOptions options = SmallCache(dir);
  options.explicit_path = dir / "missing.dvoc";
  EXPECT_THROW(LoadOrBuildDefaultVocabulary(options), InputError);
  const Vocabulary built = LoadOrBuildDefaultVocabulary(SmallCache(dir));
  built.Save(options.explicit_path);
  EXPECT_TRUE(LoadOrBuildDefaultVocabulary(options) == built);
}

TEST(VocabularyCacheTest, TrainingImagesChangeTheCacheKeyAndUnreadableOnesAreSkipped) {
  const auto dir = testing::ScratchDir();
  VocabularyCacheOptions options = SmallCache(dir);
  options.synthetic_images = 0;
  EXPECT_THROW(LoadOrBuildDefaultVocabulary(options), InputError);  // nothing to train on
  const auto image = dir / "frame.png";
  ASSERT_TRUE(cv::imwrite(image.string(), GenerateTexture(5, 0, TextureGeneratorOptions{})));
  options.training_images = {image, dir / "not_an_image.png"};
  const Vocabulary from_image = LoadOrBuildDefaultVocabulary(options);
  EXPECT_GT(from_image.NumWords(), 20u);
  EXPECT_EQ(from_image.NumTrainingDocuments(), 1u);
  EXPECT_NE(CachedVocabularyFileName(options), CachedVocabularyFileName(SmallCache(dir)));
}

TEST(VocabularyCacheTest, DefaultCacheDirFollowsTheEnvironment) {
  const auto saved = [](const char* name) -> std::optional<std::string> {
    const char* v = std::getenv(name);
    return v ? std::optional<std::string>(v) : std::nullopt;
  };
  const auto cache = saved("DROPD_CACHE"), xdg = saved("XDG_CACHE_HOME"), home = saved("HOME");
  ::setenv("DROPD_CACHE", "/tmp/a", 1);
  ::setenv("XDG_CACHE_HOME", "/tmp/b", 1);
  ::setenv("HOME", "/tmp/c", 1);
  EXPECT_EQ(DefaultCacheDir(), std::filesystem::path("/tmp/a"));
  ::unsetenv("DROPD_CACHE");
  EXPECT_EQ(DefaultCacheDir(), std::filesystem::path("/tmp/b/dropd"));
  ::unsetenv("XDG_CACHE_HOME");
  EXPECT_EQ(DefaultCacheDir(), std::filesystem::path("/tmp/c/.cache/dropd"));
  ::unsetenv("HOME");
  EXPECT_EQ(DefaultCacheDir(), std::nullopt);
  const auto restore = [](const char* name, const std::optional<std::string>& v) {
    if (v) ::setenv(name, v->c_str(), 1);
  };
  restore("DROPD_CACHE", cache);
  restore("XDG_CACHE_HOME", xdg);
  restore("HOME", home);
}

TEST(VocabularyTrainerTest, ReadsEvenlySpacedFramesOfATumSequence) {
  DROPD_REQUIRE_DATA(sequence, kTumFr1XyzClip);
  VocabularyTrainer trainer;
  EXPECT_EQ(trainer.AddSequence(sequence.string(), 3), 3u);
  ASSERT_EQ(trainer.NumDocuments(), 3u);
  for (const auto& doc : trainer.documents()) EXPECT_GT(doc.size(), 500u);
  EXPECT_THROW(trainer.AddSequence((testing::ScratchDir() / "nothing").string(), 3), InputError);
}

}  // namespace
}  // namespace dropd::slam
