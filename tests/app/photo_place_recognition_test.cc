// Loop detection on frames rendered with real-photo textures, through the default vocabulary and
// the keyframe database (no hand-fed candidate): revisits of a rotating camera must be found and
// no top candidate may come from another place.

#include <gtest/gtest.h>

#include "app/dropd_cli.h"
#include "common/test_env.h"
#include "dropd/eval/place_recognition_eval.h"
#include "dropd/io/sequence_factory.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/slam/vocabulary_cache.h"
#include "sim/photo_test_env.h"

namespace dropd {
namespace {

namespace fs = std::filesystem;

TEST(PhotoPlaceRecognitionTest, RevisitsOfPhotoSceneAreFoundThroughTheVocabulary) {
  DROPD_REQUIRE_PHOTOS();
  const fs::path dir = dropd::testing::ScratchDir();
  const fs::path sequence = dir / "photo_rotation";
  const auto sim = dropd::testing::RunDropd("sim --scenario photo_rotation --size 320x240 --out " +
                                                dropd::testing::Quote(sequence.string()),
                                            dir);
  ASSERT_EQ(sim.exit_code, 0) << sim.err;
  const slam::Vocabulary vocabulary = slam::LoadOrBuildDefaultVocabulary({});
  io::SequenceOptions sequence_options;
  sequence_options.tum.load_depth = false;
  const auto reader = io::OpenSequence(sequence.string(), sequence_options);
  const io::Trajectory truth = io::ReadTumTrajectory(sequence / "groundtruth.txt");
  const auto c = eval::EvaluatePlaceRecognition(*reader, truth, vocabulary, {});
  std::printf(
      "photo_rotation 320x240: %zu keyframes, revisits %d, found %d, answered %d, correct %d, "
      "other place %d\n",
      c.keyframes, c.revisits, c.found, c.answered, c.correct, c.other_place);
  ASSERT_GE(c.revisits, 5) << "the scene no longer revisits places: the test lost its point";
  EXPECT_GE(c.found, 0.75 * c.revisits);
  EXPECT_EQ(c.other_place, 0);
  EXPECT_GE(c.correct, 0.9 * c.answered);
}

}  // namespace
}  // namespace dropd
