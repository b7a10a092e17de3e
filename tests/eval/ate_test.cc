#include "dropd/eval/ate.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include "dropd/core/errors.h"
#include "eval/synthetic_trajectory.h"
#include "io/io_test_util.h"

namespace dropd::eval {
namespace {

using dropd::testing::AddNoise;
using dropd::testing::ErrorMessage;
using dropd::testing::KnownSim3;
using dropd::testing::MakeTrajectory;
using dropd::testing::Sim3Difference;
using dropd::testing::Transform;
using ::testing::HasSubstr;

AteOptions WithAlign(AteOptions::Align align) {
  AteOptions options;
  options.align = align;
  return options;
}

TEST(AteTest, RigidTransformIsRecoveredAndAteVanishes) {
  const auto gt = MakeTrajectory(300);
  const Sim3d T = KnownSim3(1.0);
  const AteResult r = ComputeAte(gt, Transform(gt, T), WithAlign(AteOptions::kSe3));
  EXPECT_EQ(r.pairs, 300);
  EXPECT_LT(Sim3Difference(r.alignment, T.Inverse()), 1e-9);
  EXPECT_EQ(r.scale, 1.0);
  EXPECT_LT(r.rmse, 1e-9);
  EXPECT_LT(r.max, 1e-9);
  // The aligned estimate coincides with the ground truth, rotations included.
  for (std::size_t i = 0; i < gt.size(); ++i) {
    EXPECT_LT(r.est_aligned[i].T_world_cam.AngleTo(gt[i].T_world_cam), 1e-9);
  }
}

TEST(AteTest, SimilarityIsRecoveredWithSim3AndNotWithSe3) {
  const auto gt = MakeTrajectory(300);
  const Sim3d S = KnownSim3(0.42);
  const auto est = Transform(gt, S);
  const AteResult sim3 = ComputeAte(gt, est, WithAlign(AteOptions::kSim3));
  EXPECT_LT(Sim3Difference(sim3.alignment, S.Inverse()), 1e-9);
  EXPECT_NEAR(sim3.scale, 1.0 / 0.42, 1e-9);
  EXPECT_LT(sim3.rmse, 1e-9);
  const AteResult se3 = ComputeAte(gt, est, WithAlign(AteOptions::kSe3));
  EXPECT_EQ(se3.scale, 1.0);
  EXPECT_GT(se3.rmse, 0.05);  // a scale error cannot be explained by a rigid motion
}

TEST(AteTest, AlignmentMakesAteInvariantToTheEstimatesFrame) {
  const auto gt = MakeTrajectory(400);
  const auto noisy = AddNoise(gt, 0.02, 0.01, 42);
  for (const double scale : {1.0, 2.5}) {
    const auto align = scale == 1.0 ? AteOptions::kSe3 : AteOptions::kSim3;
    const AteResult plain = ComputeAte(gt, noisy, WithAlign(align));
    const AteResult moved = ComputeAte(gt, Transform(noisy, KnownSim3(scale)), WithAlign(align));
    EXPECT_GT(plain.rmse, 0.01);
    EXPECT_NEAR(moved.rmse, plain.rmse, 1e-9);
    EXPECT_NEAR(moved.mean, plain.mean, 1e-9);
    EXPECT_NEAR(moved.median, plain.median, 1e-9);
    EXPECT_NEAR(moved.std, plain.std, 1e-9);
    EXPECT_NEAR(moved.max, plain.max, 1e-9);
    EXPECT_NEAR(moved.scale, plain.scale / scale, 1e-9);
    for (std::size_t i = 0; i < plain.errors.size(); ++i) {
      ASSERT_NEAR(moved.errors[i], plain.errors[i], 1e-9) << i;
    }
  }
}

TEST(AteTest, ScaleOfANoisyMonocularEstimateIsRecovered) {
  const auto gt = MakeTrajectory(600);
  const auto est = Transform(AddNoise(gt, 0.005, 0.0, 7), KnownSim3(3.0));
  const AteResult r = ComputeAte(gt, est, WithAlign(AteOptions::kSim3));
  EXPECT_NEAR(r.scale, 1.0 / 3.0, 1e-3);
  EXPECT_NEAR(r.rmse, 0.005 * std::sqrt(3.0), 0.002);  // 3D Gaussian of sigma 5 mm
}

TEST(AteTest, StatisticsWithoutAlignmentHaveKnownValues) {
  // Offsets of 1, 2, 3, 4 cm along x: errors are exactly those distances.
  auto gt = MakeTrajectory(4);
  auto est = gt;
  for (int i = 0; i < 4; ++i) {
    est[i].T_world_cam.SetTranslation(gt[i].T_world_cam.translation() +
                                      Vec3d(0.01 * (i + 1), 0, 0));
  }
  const AteResult r = ComputeAte(gt, est, WithAlign(AteOptions::kNone));
  EXPECT_NEAR(r.rmse, std::sqrt((1 + 4 + 9 + 16) / 4.0) * 0.01, 1e-12);
  EXPECT_NEAR(r.mean, 0.025, 1e-12);
  EXPECT_NEAR(r.median, 0.025, 1e-12);
  EXPECT_NEAR(r.std, std::sqrt(1.25) * 0.01, 1e-12);  // population std, numpy.std / evo
  EXPECT_NEAR(r.min, 0.01, 1e-12);
  EXPECT_NEAR(r.max, 0.04, 1e-12);
  EXPECT_EQ(r.scale, 1.0);
}

TEST(AteTest, TimestampsAreMatchedWithMaxDifferenceAndOffset) {
  const auto gt = MakeTrajectory(200, 100.0);  // 100 Hz ground truth
  io::Trajectory est;
  for (std::size_t i = 0; i < gt.size(); i += 3) {  // ~33 Hz estimate, stamps 4 ms late
    est.push_back({gt[i].timestamp + 0.004, gt[i].T_world_cam});
  }
  AteOptions options;
  options.align = AteOptions::kNone;
  options.max_difference = 0.02;
  const AteResult late = ComputeAte(gt, est, options);
  EXPECT_EQ(late.pairs, static_cast<int>(est.size()));
  EXPECT_LT(late.rmse, 1e-12);  // the 4 ms lag is within the window; nearest stamp wins
  EXPECT_EQ(late.timestamps.front(), est.front().timestamp);
  options.max_difference = 0.003;
  EXPECT_THROW(ComputeAte(gt, est, options), InputError);
  options.offset = -0.004;
  EXPECT_EQ(ComputeAte(gt, est, options).pairs, static_cast<int>(est.size()));
}

TEST(AteTest, EmptyIntersectionAndTooFewPairsAreClearErrors) {
  const auto gt = MakeTrajectory(50, 30.0, 1000.0);
  const auto later = MakeTrajectory(50, 30.0, 2000.0);
  const std::string message = ErrorMessage<InputError>([&] { ComputeAte(gt, later); });
  EXPECT_THAT(message, HasSubstr("no timestamps of the estimate match the ground truth"));
  EXPECT_THAT(message, HasSubstr("max_difference 0.02 s"));
  EXPECT_THAT(message, HasSubstr("ground truth spans 1000.000000 .."));
  EXPECT_THAT(message, HasSubstr("estimate spans 2000.000000 .."));
  const io::Trajectory two(gt.begin(), gt.begin() + 2);
  EXPECT_THAT(ErrorMessage<InputError>([&] { ComputeAte(gt, two); }), HasSubstr("at least 3"));
  EXPECT_EQ(ComputeAte(gt, two, WithAlign(AteOptions::kNone)).pairs, 2);
  AteOptions bad;
  bad.max_difference = 0.0;
  EXPECT_THROW(ComputeAte(gt, gt, bad), ConfigError);
}

TEST(AteTest, OptionsFromYaml) {
  const auto yaml = YamlReader::FromString(
      "eval:\n  align: sim3\n  max_difference: 0.01\n  offset: 0.5\n", "run.yaml");
  const AteOptions options = ReadAteOptions(yaml);
  EXPECT_EQ(options.align, AteOptions::kSim3);
  EXPECT_DOUBLE_EQ(options.max_difference, 0.01);
  EXPECT_DOUBLE_EQ(options.offset, 0.5);
  EXPECT_EQ(ReadAteOptions(YamlReader::FromString("x: 1\n", "e.yaml")).align, AteOptions::kSe3);
  EXPECT_THAT(ErrorMessage<ConfigError>([] {
                ReadAteOptions(YamlReader::FromString("eval:\n  align: affine\n", "a.yaml"));
              }),
              HasSubstr("'eval.align': expected none|se3|sim3, got 'affine'"));
  EXPECT_THAT(ErrorMessage<ConfigError>([] {
                ReadAteOptions(YamlReader::FromString("eval:\n  max_difference: 0\n", "m.yaml"));
              }),
              HasSubstr("'eval.max_difference': must be a positive number of seconds"));
  EXPECT_THAT(ErrorMessage<ConfigError>([] {
                ReadAteOptions(YamlReader::FromString("eval:\n  offset: soon\n", "o.yaml"));
              }),
              HasSubstr("o.yaml:2"));
}

}  // namespace
}  // namespace dropd::eval
