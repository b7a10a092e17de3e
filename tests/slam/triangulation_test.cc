#include <gtest/gtest.h>

#include "dropd/core/so3.h"
#include "dropd/slam/triangulation.h"

namespace dropd::slam {
namespace {

TEST(TriangulationTest, RecoversPointFromTwoExactViews) {
  const PinholeCamera camera(640, 480, 525.0, 525.0, 319.5, 239.5);
  const Rigid3d T1;
  const Rigid3d T2(so3::ExpQuat(Vec3d(0.0, -0.1, 0.0)), Vec3d(-0.3, 0.0, 0.05));
  const Vec3d X(0.4, -0.2, 3.5);
  const auto result = TriangulateTwoView(camera, T1, camera.ProjectUndistorted(T1 * X), T2,
                                         camera.ProjectUndistorted(T2 * X));
  ASSERT_TRUE(result.has_value());
  EXPECT_LT((*result - X).norm(), 1e-9);
}

}  // namespace
}  // namespace dropd::slam
