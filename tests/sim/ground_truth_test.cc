// The rendered ground truth is exact: depth reprojected with the true poses and intrinsics lands on
// the same surface in another frame, colours agree there (Lambertian, textures in surface
// coordinates), and people are exactly the pixels that do not follow the static world.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <limits>

#include "sim/sim_test_util.h"

namespace dropd::sim::testing {
namespace {

// Float depth at pixel centres; 1 mm is far above its rounding error and far below a pixel's
// footprint, so only an inconsistent pose, intrinsic or depth definition can exceed it.
constexpr double kDepthTolerance = 0.001;
constexpr double kMinAgreeFraction = 0.95;

TEST(GroundTruthTest, StaticDepthReprojectsExactly) {
  Scenario s = SmallScenario("static_room");
  const RenderedFrame a = RenderFrame(&s, 0);
  for (int j : {1, 10, 29}) {
    const RenderedFrame b = RenderFrame(&s, j);
    const ReprojectionStats r =
        Reproject(s.camera, a, s.motion->PoseAt(s.FrameTime(0)), b,
                  s.motion->PoseAt(s.FrameTime(j)), IsStaticId, IsStaticId, kDepthTolerance);
    // Most of the image overlaps between these frames.
    EXPECT_GT(r.candidates, a.depth.total() / 2) << "frame " << j;
    EXPECT_GT(r.agree_fraction(), kMinAgreeFraction) << "frame " << j;
  }
}

TEST(GroundTruthTest, WrongPoseOrRayLengthDepthIsDetected) {
  // The check above must be able to fail: a 1 cm pose error or ray length instead of z breaks it.
  Scenario s = SmallScenario("static_room");
  const RenderedFrame a = RenderFrame(&s, 0);
  const RenderedFrame b = RenderFrame(&s, 10);
  const Rigid3d T_a = s.motion->PoseAt(0.0);
  const Rigid3d T_b = s.motion->PoseAt(s.FrameTime(10));
  const Rigid3d shifted = T_b * Rigid3d(Quatd::Identity(), Vec3d(0.01, 0.0, 0.0));
  EXPECT_LT(Reproject(s.camera, a, T_a, b, shifted, IsStaticId, IsStaticId, kDepthTolerance)
                .agree_fraction(),
            0.5);
  RenderedFrame ray_length = a;
  ray_length.depth = a.depth.clone();
  for (int y = 0; y < a.depth.rows; ++y) {
    for (int x = 0; x < a.depth.cols; ++x) {
      const Vec3d ray = s.camera.BackprojectUndistorted(Vec2d(x, y), 1.0);
      ray_length.depth.at<float>(y, x) *= static_cast<float>(ray.norm());
    }
  }
  EXPECT_LT(Reproject(s.camera, ray_length, T_a, b, T_b, IsStaticId, IsStaticId, kDepthTolerance)
                .agree_fraction(),
            0.5);
}

TEST(GroundTruthTest, ColoursAgreeWhereDepthAgrees) {
  Scenario s = SmallScenario("static_room", 320, 240);
  const RenderedFrame a = RenderFrame(&s, 0);
  const RenderedFrame b = RenderFrame(&s, 3);
  const ReprojectionStats r =
      Reproject(s.camera, a, s.motion->PoseAt(0.0), b, s.motion->PoseAt(s.FrameTime(3)), IsStaticId,
                IsStaticId, kDepthTolerance);
  ASSERT_GT(r.depth_agree, 10000);
  // Interpolating a textured image at sub-pixel positions costs a little at texture edges; a
  // view-dependent or misregistered texture would be off by tens of grey levels.
  EXPECT_LT(r.median_gray_diff, 2.0);
  EXPECT_LT(r.p90_gray_diff, 12.0);
}

TEST(GroundTruthTest, PeopleAreMaskedAndOnlyPeopleMove) {
  Scenario s = SmallScenario("walking_people", 160, 120, 150);
  const int first = FrameWithMostPeople(&s, 10);
  const RenderedFrame a = RenderFrame(&s, first);
  const RenderedFrame b = RenderFrame(&s, first + 15);
  const Rigid3d T_a = s.motion->PoseAt(s.FrameTime(first));
  const Rigid3d T_b = s.motion->PoseAt(s.FrameTime(first + 15));
  ASSERT_GT(CountPersonPixels(a), 2000) << "people cover a large part of the view";
  // Everything outside the masks is static, even with people walking through the view ...
  const ReprojectionStats background =
      Reproject(s.camera, a, T_a, b, T_b, IsStaticId, IsStaticId, kDepthTolerance);
  EXPECT_GT(background.agree_fraction(), kMinAgreeFraction);
  // ... and the masked pixels do not follow the camera motion (they would leak into the static
  // check if the masks missed them).
  const ReprojectionStats people =
      Reproject(s.camera, a, T_a, b, T_b, IsPersonId, AnyId, kDepthTolerance);
  ASSERT_GT(people.candidates, 100);
  EXPECT_LT(people.agree_fraction(), 0.3);
}

TEST(GroundTruthTest, PersonPixelsLieOnThatPersonsSurface) {
  Scenario s = SmallScenario("walking_people", 160, 120, 150);
  const int frame = FrameWithMostPeople(&s, 10);
  const RenderedFrame f = RenderFrame(&s, frame);
  const double t = s.FrameTime(frame);
  const Rigid3d T_world_cam = s.motion->PoseAt(t);
  int checked = 0;
  double worst = 0.0;
  for (const WalkingPerson& person : s.scene.people()) {
    std::vector<SurfacePolygon> mesh;
    person.AppendPolygons(t, &mesh);
    for (int y = 0; y < f.depth.rows; y += 2) {
      for (int x = 0; x < f.depth.cols; x += 2) {
        if (f.instance.at<std::uint16_t>(y, x) != person.instance_id()) continue;
        const Vec3d p =
            T_world_cam * s.camera.BackprojectUndistorted(Vec2d(x, y), f.depth.at<float>(y, x));
        double own = std::numeric_limits<double>::infinity();
        for (const SurfacePolygon& polygon : mesh)
          own = std::min(own, DistanceToPolygon(p, polygon));
        worst = std::max(worst, own);
        ++checked;
      }
    }
  }
  ASSERT_GT(checked, 200);
  EXPECT_LT(worst, 1e-4);  // float depth of a point metres away
}

TEST(GroundTruthTest, MotionBlurSmearsColourButKeepsTheFramesGeometry) {
  Scenario s = SmallScenario("fast_motion", 320, 240, 90);
  ASSERT_GT(s.render.blur_samples, 1) << "fast_motion blurs by default";
  Renderer::Options sharp_options = s.render;
  sharp_options.blur_samples = 1;
  Renderer blurred(s.camera, s.render);
  Renderer sharp(s.camera, sharp_options);
  // The fastest-turning frame of the first three seconds.
  int frame = 0;
  double fastest = 0.0;
  for (int f = 0; f + 1 < s.num_frames; ++f) {
    const double turn =
        s.motion->PoseAt(s.FrameTime(f)).AngleTo(s.motion->PoseAt(s.FrameTime(f + 1)));
    if (turn > fastest) {
      fastest = turn;
      frame = f;
    }
  }
  ASSERT_GT(fastest * s.fps, 1.0) << "fast_motion turns faster than 1 rad/s at times";
  const RenderedFrame b = blurred.Render(s.scene, *s.motion, s.FrameTime(frame), 1.0 / s.fps, 0);
  const RenderedFrame a = sharp.Render(s.scene, *s.motion, s.FrameTime(frame), 1.0 / s.fps, 0);
  // Depth and ids belong to the frame's timestamp, as does the groundtruth pose.
  EXPECT_EQ(cv::norm(a.depth, b.depth, cv::NORM_INF), 0.0);
  EXPECT_EQ(cv::norm(a.instance, b.instance, cv::NORM_INF), 0.0);
  // The colour is smeared along the motion: less high-frequency energy.
  const auto sharpness = [](const cv::Mat& image) {
    cv::Mat gray, lap;
    cv::cvtColor(image, gray, cv::COLOR_BGR2GRAY);
    cv::Laplacian(gray, lap, CV_32F);
    cv::Scalar mean, stddev;
    cv::meanStdDev(lap, mean, stddev);
    return stddev[0];
  };
  EXPECT_LT(sharpness(b.image), 0.7 * sharpness(a.image));
}

}  // namespace
}  // namespace dropd::sim::testing
