// Real photographs as textures: the library finds photos or names the missing one, the kPhoto
// style keeps the photo's pixels and proportions, a rendered photo quad shows the photo (its pixel
// statistics match the source) and is marked in RenderedFrame::photo, and every photo_* scenario
// of the structured suite renders with photos in view.

#include <gtest/gtest.h>

#include <opencv2/imgcodecs.hpp>
#include <opencv2/imgproc.hpp>

#include <cmath>

#include "common/test_env.h"
#include "dropd/core/errors.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/sim/photo_library.h"
#include "dropd/sim/photo_scenarios.h"
#include "dropd/sim/quad_face.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/surface_style.h"
#include "sim/photo_test_env.h"

namespace dropd::sim {
namespace {

constexpr double kQuadDistance = 2.0;
constexpr double kQuadWidth = 1.0;
constexpr double kQuadHeight = 0.75;

// A smooth synthetic "photo" with structure at several scales.
cv::Mat SyntheticPhoto() {
  cv::Mat photo(300, 400, CV_8UC3);
  for (int y = 0; y < photo.rows; ++y) {
    for (int x = 0; x < photo.cols; ++x) {
      photo.at<cv::Vec3b>(y, x) =
          cv::Vec3b(static_cast<uchar>(40 + x / 2), static_cast<uchar>(200 - y / 2),
                    static_cast<uchar>(128 + 60 * std::sin(x * 0.05)));
    }
  }
  cv::circle(photo, cv::Point(120, 150), 60, cv::Scalar(20, 30, 220), cv::FILLED);
  cv::rectangle(photo, cv::Rect(250, 60, 100, 80), cv::Scalar(240, 240, 240), cv::FILLED);
  return photo;
}

struct QuadView {
  RenderedFrame frame;
  cv::Rect2d rect;  // the quad's projection, pixels (edges, not centres)
};

// The photo on a 1 x 0.75 m quad 2 m straight ahead of a 160x120 camera, lit by ambient light 1
// (so its texture is the photo itself), image noise off.
QuadView RenderPhotoQuad(const cv::Mat& photo) {
  Scene scene;
  const SurfaceTexture tex = PhotoSurface(photo, kQuadWidth, kQuadHeight);
  const int material = scene.AddTexture(tex.image, /*photo=*/true);
  const QuadFace face = QuadFace::Make(Vec3d(0, 0, kQuadDistance), -Vec3d::UnitZ(), -Vec3d::UnitY(),
                                       kQuadWidth, kQuadHeight);
  scene.AddObject({face.ToPolygon(tex.texel_size, material, 0)});
  Lighting light;
  light.ambient = 1.0;
  scene.SetLighting(light);
  scene.Finalize();
  const PinholeCamera camera = SimCamera(160, 120);
  Renderer::Options options;
  options.noise.enabled = false;
  Renderer renderer(camera, options);
  QuadView view;
  view.frame = renderer.Render(scene, 0.0, Rigid3d(), 0);
  const double w = camera.fx() * kQuadWidth / kQuadDistance;
  const double h = camera.fy() * kQuadHeight / kQuadDistance;
  // Pixel centres are at integers; the principal point is a centre, so edges are at +-0.5.
  view.rect = cv::Rect2d(camera.cx() + 0.5 - 0.5 * w, camera.cy() + 0.5 - 0.5 * h, w, h);
  return view;
}

// The rendered quad against the photo (cropped as PhotoSurface crops it) resampled to the same
// pixels: correlation of the grey values and their mean and spread.
void ExpectQuadShowsPhoto(const cv::Mat& photo) {
  const QuadView view = RenderPhotoQuad(photo);
  const cv::Mat texture = PhotoSurface(photo, kQuadWidth, kQuadHeight).image;
  const cv::Rect inner(
      static_cast<int>(std::ceil(view.rect.x)) + 1, static_cast<int>(std::ceil(view.rect.y)) + 1,
      static_cast<int>(view.rect.width) - 3, static_cast<int>(view.rect.height) - 3);
  // Area-average the photo down to the rendered size first, as the mip-mapping does.
  cv::Mat small;
  cv::resize(texture, small,
             cv::Size(static_cast<int>(std::lround(view.rect.width)),
                      static_cast<int>(std::lround(view.rect.height))),
             0, 0, cv::INTER_AREA);
  cv::Mat map_x(inner.size(), CV_32FC1), map_y(inner.size(), CV_32FC1);
  for (int y = 0; y < inner.height; ++y) {
    for (int x = 0; x < inner.width; ++x) {
      map_x.at<float>(y, x) = static_cast<float>(
          (inner.x + x + 0.5 - view.rect.x) / view.rect.width * small.cols - 0.5);
      map_y.at<float>(y, x) = static_cast<float>(
          (inner.y + y + 0.5 - view.rect.y) / view.rect.height * small.rows - 0.5);
    }
  }
  cv::Mat expected, expected_grey, rendered_grey;
  cv::remap(small, expected, map_x, map_y, cv::INTER_LINEAR, cv::BORDER_REPLICATE);
  cv::cvtColor(expected, expected_grey, cv::COLOR_BGR2GRAY);
  cv::cvtColor(view.frame.image(inner), rendered_grey, cv::COLOR_BGR2GRAY);
  cv::Mat e, r;
  expected_grey.convertTo(e, CV_64F);
  rendered_grey.convertTo(r, CV_64F);
  cv::Scalar em, es, rm, rs;
  cv::meanStdDev(e, em, es);
  cv::meanStdDev(r, rm, rs);
  const double correlation = cv::mean((e - em[0]).mul(r - rm[0]))[0] / (es[0] * rs[0]);
  EXPECT_GT(correlation, 0.9);
  EXPECT_NEAR(rm[0], em[0], 4.0);
  EXPECT_NEAR(rs[0], es[0], 0.15 * es[0]);
  // The photo mask is the quad: every centre inside it, none outside (one pixel of slack).
  const int inside = cv::countNonZero(view.frame.photo(inner));
  EXPECT_EQ(inside, inner.area());
  const double area = view.rect.width * view.rect.height;
  EXPECT_NEAR(cv::countNonZero(view.frame.photo), area, 2.0 * (view.rect.width + view.rect.height));
}

TEST(PhotoLibraryTest, NamesAMissingOrBrokenPhoto) {
  const auto dir = dropd::testing::ScratchDir();
  PhotoLibrary library({dir});
  try {
    library.Get("no_such_photo.jpg");
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find("no_such_photo.jpg"), std::string::npos);
    EXPECT_NE(std::string(e.what()).find("opencv-doc"), std::string::npos);
  }
  dropd::testing::WriteFile(dir / "broken.jpg", "not a jpeg");
  EXPECT_THROW(library.Get("broken.jpg"), InputError);
  EXPECT_THROW(PhotoLibrary({""}), ConfigError);
}

TEST(PhotoLibraryTest, LoadsAndCachesAPhoto) {
  const auto dir = dropd::testing::ScratchDir();
  const cv::Mat photo = SyntheticPhoto();
  ASSERT_TRUE(cv::imwrite((dir / "synthetic.png").string(), photo));
  PhotoLibrary library({dir});
  const cv::Mat& loaded = library.Get("synthetic.png");
  EXPECT_EQ(cv::norm(loaded, photo, cv::NORM_INF), 0.0);
  EXPECT_EQ(library.Get("synthetic.png").data, loaded.data);  // decoded once
}

TEST(PhotoSurfaceTest, CropsToTheFaceAspectAtThePhotosResolution) {
  const cv::Mat photo = SyntheticPhoto();  // 400 x 300
  const SurfaceTexture square = PhotoSurface(photo, 0.6, 0.6);
  EXPECT_EQ(square.image.size(), cv::Size(300, 300));
  EXPECT_DOUBLE_EQ(square.texel_size, 0.6 / 300);
  EXPECT_EQ(cv::norm(square.image, photo(cv::Rect(50, 0, 300, 300)), cv::NORM_INF), 0.0);
  const SurfaceTexture wide = PhotoSurface(photo, 2.0, 0.5);
  EXPECT_EQ(wide.image.size(), cv::Size(400, 100));
}

TEST(PhotoRenderTest, QuadShowsTheSyntheticPhoto) { ExpectQuadShowsPhoto(SyntheticPhoto()); }

TEST(PhotoRenderTest, QuadShowsTheRealPhotos) {
  DROPD_REQUIRE_PHOTOS();
  PhotoLibrary library({kDefaultPhotoDir});
  for (const char* name : {"baboon.jpg", "starry_night.jpg", "building.jpg"}) {
    SCOPED_TRACE(name);
    ExpectQuadShowsPhoto(library.Get(name));
  }
}

TEST(PhotoRenderTest, ProceduralScenesHaveNoPhotoPixels) {
  ScenarioOptions o;
  o.name = "static_room";
  o.width = 160;
  o.height = 120;
  Scenario s = MakeScenario(o);
  Renderer renderer(s.camera, s.render);
  const RenderedFrame f = renderer.Render(s.scene, *s.motion, 0.0, 1.0 / s.fps, 0);
  ASSERT_EQ(f.photo.type(), CV_8UC1);
  EXPECT_EQ(cv::countNonZero(f.photo), 0);
}

TEST(PhotoScenarioTest, MissingPhotoFolderNamesThePhoto) {
  ScenarioOptions o;
  o.name = "photo_room";
  o.width = 160;
  o.height = 120;
  o.photo_dir = dropd::testing::ScratchDir();
  try {
    MakeScenario(o);
    FAIL() << "expected InputError";
  } catch (const InputError& e) {
    EXPECT_NE(std::string(e.what()).find(PhotoDecorFiles(RoomLayout{}).front()), std::string::npos);
  }
}

TEST(PhotoScenarioTest, EverySuiteScenarioRendersWithPhotosInView) {
  DROPD_REQUIRE_PHOTOS();
  DROPD_REQUIRE_DATA(trajectory, kPhotoDeskTrajectory);
  ASSERT_EQ(PhotoScenarioNames().size(), 6u);
  for (const std::string& name : PhotoScenarioNames()) {
    SCOPED_TRACE(name);
    ScenarioOptions o;
    o.name = name;
    o.width = 160;
    o.height = 120;
    o.image_noise = false;
    Scenario s = MakeScenario(o);
    EXPECT_GE(s.num_frames, 150);
    EXPECT_LE(s.num_frames, 300);
    EXPECT_EQ(s.scene.people().size(), name == "photo_people" ? 2u : 0u);
    EXPECT_EQ(s.render.blur_samples > 1, name == "photo_rotation");
    Renderer renderer(s.camera, s.render);
    double most_photo = 0.0;
    for (int i : {0, s.num_frames / 2, s.num_frames - 1}) {
      const RenderedFrame f = renderer.Render(s.scene, *s.motion, s.FrameTime(i), 1.0 / s.fps, 0);
      EXPECT_GT(cv::countNonZero(f.depth > 0.0f), 0.99 * f.depth.total()) << "frame " << i;
      most_photo = std::max(most_photo, cv::countNonZero(f.photo) / double(f.photo.total()));
    }
    EXPECT_GT(most_photo, 0.05);
  }
}

}  // namespace
}  // namespace dropd::sim
