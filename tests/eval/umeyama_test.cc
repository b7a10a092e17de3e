#include "dropd/eval/umeyama.h"

#include <gmock/gmock.h>
#include <gtest/gtest.h>

#include <random>

#include "dropd/core/errors.h"
#include "eval/synthetic_trajectory.h"
#include "io/io_test_util.h"

namespace dropd::eval {
namespace {

using dropd::testing::ErrorMessage;
using dropd::testing::KnownSim3;
using dropd::testing::Sim3Difference;
using ::testing::HasSubstr;

std::vector<Vec3d> RandomPoints(int n, unsigned seed) {
  std::mt19937 rng(seed);
  std::uniform_real_distribution<double> u(-2.0, 2.0);
  std::vector<Vec3d> points;
  for (int i = 0; i < n; ++i) points.emplace_back(u(rng), u(rng), u(rng));
  return points;
}

std::vector<Vec3d> Apply(const Sim3d& s, const std::vector<Vec3d>& points) {
  std::vector<Vec3d> out;
  for (const auto& p : points) out.push_back(s * p);
  return out;
}

double Cost(const Sim3d& s, const std::vector<Vec3d>& source, const std::vector<Vec3d>& target) {
  double cost = 0.0;
  for (std::size_t i = 0; i < source.size(); ++i) cost += (target[i] - s * source[i]).squaredNorm();
  return cost;
}

// Every small step in rotation, translation (and scale, if fitted) away from `best` costs more.
void ExpectLocalMinimum(const Sim3d& best, const std::vector<Vec3d>& source,
                        const std::vector<Vec3d>& target, bool with_scale) {
  const double best_cost = Cost(best, source, target);
  constexpr double kStep = 1e-4;
  for (int k = 0; k < (with_scale ? 7 : 6); ++k) {
    for (double sign : {-1.0, 1.0}) {
      Vec3d w = Vec3d::Zero(), t = best.translation();
      double scale = best.scale();
      if (k < 3)
        w(k) = sign * kStep;
      else if (k < 6)
        t(k - 3) += sign * kStep;
      else
        scale *= 1.0 + sign * kStep;
      const Sim3d perturbed(scale, so3::ExpQuat(w) * best.rotation(), t);
      EXPECT_GT(Cost(perturbed, source, target), best_cost) << "direction " << k;
    }
  }
}

TEST(UmeyamaTest, RecoversRigidTransformExactly) {
  const auto source = RandomPoints(50, 1);
  const Sim3d truth = KnownSim3(1.0);
  const Sim3d estimate = Umeyama(source, Apply(truth, source));
  EXPECT_LT(Sim3Difference(estimate, truth), 1e-12);
  EXPECT_EQ(estimate.scale(), 1.0);
}

TEST(UmeyamaTest, RecoversSimilarityWithScale) {
  const auto source = RandomPoints(3, 2);  // the minimum
  const Sim3d truth = KnownSim3(0.37);
  UmeyamaOptions options;
  options.with_scale = true;
  EXPECT_LT(Sim3Difference(Umeyama(source, Apply(truth, source), options), truth), 1e-12);
  // Without scale the best rigid fit is not the truth, and it keeps scale 1.
  const Sim3d rigid = Umeyama(source, Apply(truth, source));
  EXPECT_EQ(rigid.scale(), 1.0);
  EXPECT_GT(Sim3Difference(rigid, truth), 0.1);
}

TEST(UmeyamaTest, MirroredTargetStillGivesAProperRotation) {
  const auto source = RandomPoints(30, 3);
  std::vector<Vec3d> mirrored;
  for (const auto& p : source) mirrored.emplace_back(p.x(), p.y(), -p.z());
  for (bool with_scale : {false, true}) {
    UmeyamaOptions options;
    options.with_scale = with_scale;
    const Sim3d s = Umeyama(source, mirrored, options);
    EXPECT_NEAR(s.rotation().toRotationMatrix().determinant(), 1.0, 1e-12);
    EXPECT_GT(s.scale(), 0.0);
    // The best proper rotation, not a reflection forced into a quaternion.
    ExpectLocalMinimum(s, source, mirrored, with_scale);
  }
}

TEST(UmeyamaTest, NoisyFitIsALocalMinimumOfTheCost) {
  const auto source = RandomPoints(40, 4);
  auto target = Apply(KnownSim3(1.7), source);
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.05);
  for (auto& p : target) p += Vec3d(noise(rng), noise(rng), noise(rng));
  UmeyamaOptions options;
  options.with_scale = true;
  const Sim3d best = Umeyama(source, target, options);
  EXPECT_NEAR(best.scale(), 1.7, 0.01);
  ExpectLocalMinimum(best, source, target, true);
}

TEST(UmeyamaTest, RejectsTooFewDegenerateAndNonFiniteInput) {
  const auto two = RandomPoints(2, 6);
  EXPECT_THAT(ErrorMessage<InputError>([&] { Umeyama(two, two); }), HasSubstr("at least 3"));
  std::vector<Vec3d> line, same;
  for (int i = 0; i < 10; ++i) {
    line.emplace_back(0.1 * i, 0.2 * i, -0.3 * i);
    same.emplace_back(1.0, 2.0, 3.0);
  }
  EXPECT_THAT(ErrorMessage<InputError>([&] { Umeyama(line, line); }), HasSubstr("degenerate"));
  EXPECT_THAT(ErrorMessage<InputError>([&] { Umeyama(same, same); }), HasSubstr("degenerate"));
  auto nan = RandomPoints(5, 7);
  nan[2].x() = std::nan("");
  EXPECT_THAT(ErrorMessage<InputError>([&] { Umeyama(nan, nan); }), HasSubstr("not finite"));
  EXPECT_THROW(Umeyama(RandomPoints(5, 8), RandomPoints(4, 9)), InputError);
}

}  // namespace
}  // namespace dropd::eval
