// Exactness of the rasteriser on analytic configurations: depth of a plane at every pixel centre,
// coverage by the half-open fill rule (no cracks, no double cover between neighbours), frustum
// culling and texture lookups in surface coordinates.

#include <gtest/gtest.h>

#include <cmath>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/polygon_projector.h"
#include "dropd/sim/polygon_rasterizer.h"
#include "dropd/sim/quad_face.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {
namespace {

constexpr int kW = 64;
constexpr int kH = 48;
const PinholeCamera kCamera(kW, kH, 50.0, 50.0, 31.5, 23.5);
const PinholeIntrinsics kIntrinsics{kW, kH, 50.0, 50.0, 31.5, 23.5};

// A fronto-parallel wall at depth z facing the identity camera (normal -z).
QuadFace Wall(double z, double half_width, double half_height, double x_offset = 0.0) {
  return QuadFace::Make(Vec3d(x_offset, 0.0, z), -Vec3d::UnitZ(), -Vec3d::UnitY(), 2 * half_width,
                        2 * half_height);
}

Scene OneTextureScene(const std::vector<QuadFace>& faces, const cv::Mat& texture) {
  Scene scene;
  for (const QuadFace& face : faces) {
    const int m = scene.AddTexture(texture);
    scene.AddObject({face.ToPolygon(0.01, m, 7)});
  }
  scene.Finalize();
  return scene;
}

TEST(RasterizerTest, TiltedPlaneDepthIsExactAtPixelCentres) {
  // Plane through (0, 0, 2) with normal (0.3, 0.2, -1): z(x, y) solves n . (ray * z) = n . p0.
  const Vec3d n = Vec3d(0.3, 0.2, -1.0).normalized();
  const QuadFace face = QuadFace::Make(Vec3d(0, 0, 2), n, -Vec3d::UnitY(), 6.0, 6.0);
  Scene scene = OneTextureScene({face}, cv::Mat(8, 8, CV_8UC3, cv::Scalar(100, 100, 100)));
  Renderer::Options options;
  options.noise.enabled = false;
  Renderer renderer(kCamera, options);
  const RenderedFrame f = renderer.Render(scene, 0.0, Rigid3d(), 0);
  double max_error = 0.0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const Vec3d ray = kCamera.BackprojectUndistorted(Vec2d(x, y), 1.0);
      const double z = n.dot(Vec3d(0, 0, 2)) / n.dot(ray);
      ASSERT_GT(f.depth.at<float>(y, x), 0.0f);
      max_error = std::max(max_error, std::fabs(f.depth.at<float>(y, x) - z));
      EXPECT_EQ(f.instance.at<std::uint16_t>(y, x), 7);
    }
  }
  EXPECT_LT(max_error, 1e-6);  // float storage of metres
}

TEST(RasterizerTest, CoverageFollowsTheFillRuleWithoutCracks) {
  // Two walls sharing the edge x = 0.123 at depth 1: every covered pixel belongs to exactly one.
  PolygonProjector projector(kIntrinsics, 0.05);
  projector.SetPose(Rigid3d());
  const double split = 0.123;
  const QuadFace left = QuadFace::Make(Vec3d((split - 0.4) / 2, 0, 1), -Vec3d::UnitZ(),
                                       -Vec3d::UnitY(), split + 0.4, 0.6);
  const QuadFace right = QuadFace::Make(Vec3d((split + 0.4) / 2, 0, 1), -Vec3d::UnitZ(),
                                        -Vec3d::UnitY(), 0.4 - split, 0.6);
  PolygonRasterizer raster;
  raster.Reset(kW, kH, 1);
  ProjectedPolygon p;
  ASSERT_TRUE(projector.Project(left.ToPolygon(0.01, 0, 1), &p));
  raster.Draw(p, 0);
  ASSERT_TRUE(projector.Project(right.ToPolygon(0.01, 0, 2), &p));
  raster.Draw(p, 1);
  // The union spans x in [-0.4, 0.4] m, y in [-0.3, 0.3] m at z = 1: pixels with centres inside.
  int expected = 0;
  int covered = 0;
  for (int y = 0; y < kH; ++y) {
    for (int x = 0; x < kW; ++x) {
      const double mx = (x - 31.5) / 50.0;
      const double my = (y - 23.5) / 50.0;
      const bool inside = mx >= -0.4 && mx < 0.4 && my >= -0.3 && my < 0.3;
      expected += inside;
      const int id = raster.ids()[y * kW + x];
      covered += id != PolygonRasterizer::kNoPolygon;
      if (inside) {
        EXPECT_EQ(id, mx < split ? 0 : 1) << x << "," << y;
      }
    }
  }
  EXPECT_EQ(covered, expected);
}

TEST(RasterizerTest, NearestSurfaceWinsAndBackFacesAreCulled) {
  Scene scene;
  const cv::Mat grey(4, 4, CV_8UC3, cv::Scalar(90, 90, 90));
  const int m = scene.AddTexture(grey);
  scene.AddObject({Wall(3.0, 5, 5).ToPolygon(0.01, m, 1)});
  scene.AddObject({Wall(1.5, 0.2, 0.2).ToPolygon(0.01, scene.AddTexture(grey), 2)});
  // Facing away from the camera: invisible although nearest.
  const QuadFace away = QuadFace::Make(Vec3d(0, 0, 1.0), Vec3d::UnitZ(), -Vec3d::UnitY(), 4, 4);
  scene.AddObject({away.ToPolygon(0.01, scene.AddTexture(grey), 3)});
  scene.Finalize();
  Renderer::Options options;
  options.noise.enabled = false;
  Renderer renderer(kCamera, options);
  const RenderedFrame f = renderer.Render(scene, 0.0, Rigid3d(), 0);
  EXPECT_EQ(f.instance.at<std::uint16_t>(23, 31), 2);
  EXPECT_NEAR(f.depth.at<float>(23, 31), 1.5, 1e-6);
  EXPECT_EQ(f.instance.at<std::uint16_t>(2, 2), 1);
  EXPECT_NEAR(f.depth.at<float>(2, 2), 3.0, 1e-6);
}

TEST(RasterizerTest, TextureIsFixedToTheSurface) {
  // A 2x1 texture (left black, right white) on a wall: the colour switches at the wall's middle
  // whatever the camera position.
  cv::Mat tex(1, 2, CV_8UC3);
  tex.at<cv::Vec3b>(0, 0) = cv::Vec3b(0, 0, 0);
  tex.at<cv::Vec3b>(0, 1) = cv::Vec3b(255, 255, 255);
  Scene scene;
  const QuadFace wall = QuadFace::Make(Vec3d(0, 0, 2), -Vec3d::UnitZ(), -Vec3d::UnitY(), 2.0, 2.0);
  const int m = scene.AddTexture(tex);
  scene.AddObject({wall.ToPolygon(1.0, m, 1)});  // 1 m texels: two texels across the wall
  Lighting light;
  light.ambient = 1.0;
  scene.SetLighting(light);
  scene.Finalize();
  Renderer::Options options;
  options.noise.enabled = false;
  options.antialias = false;
  Renderer renderer(kCamera, options);
  for (double shift : {0.0, 0.3}) {
    const RenderedFrame f =
        renderer.Render(scene, 0.0, Rigid3d(Quatd::Identity(), Vec3d(shift, 0, 0)), 0);
    // World x = 0 (texel boundary, mid grey after bilinear filtering) projects to column cx - shift
    // f / z.
    const double column = 31.5 - shift * 50.0 / 2.0;
    const int c = static_cast<int>(std::lround(column));
    EXPECT_LT(f.image.at<cv::Vec3b>(23, c - 6)[0], f.image.at<cv::Vec3b>(23, c)[0]);
    EXPECT_LT(f.image.at<cv::Vec3b>(23, c)[0], f.image.at<cv::Vec3b>(23, c + 6)[0]);
    EXPECT_NEAR(f.image.at<cv::Vec3b>(23, c)[0], 127.5, 255.0 * 0.5 / 50.0 * 2.0 + 1.0);
  }
}

TEST(RasterizerTest, FrustumCullingKeepsVisibleSpheres) {
  PolygonProjector projector(kIntrinsics, 0.05);
  projector.SetPose(Rigid3d());
  EXPECT_TRUE(projector.SphereVisible(Vec3d(0, 0, 3), 0.1));
  EXPECT_FALSE(projector.SphereVisible(Vec3d(0, 0, -3), 0.1));
  EXPECT_FALSE(projector.SphereVisible(Vec3d(10, 0, 3), 0.1));
  EXPECT_TRUE(projector.SphereVisible(Vec3d(10, 0, 3), 9.0));
}

}  // namespace
}  // namespace dropd::sim
