// People: human proportions, feet on the floor while walking, constant walking speed, and masks
// that are exactly the rendered person surface with the projected size a 1.75 m person must have.

#include <gtest/gtest.h>
#include <opencv2/imgproc.hpp>

#include <cmath>
#include <limits>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/people_builder.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/room_builder.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/seeding.h"
#include "sim/sim_test_util.h"

namespace dropd::sim {
namespace {

WalkingPerson MakePerson(double speed, double height = 1.75) {
  WalkingPerson::Options o;
  o.speed = speed;
  o.height = height;
  WalkingPerson::Materials m;  // materials are irrelevant for geometry
  return WalkingPerson(1, WalkPath({{0, 0}, {4, 0}, {4, 3}, {0, 3}}), o, m);
}

void ZRange(const std::vector<SurfacePolygon>& polygons, double* lo, double* hi) {
  *lo = std::numeric_limits<double>::infinity();
  *hi = -*lo;
  for (const SurfacePolygon& p : polygons) {
    for (int i = 0; i < p.num_vertices; ++i) {
      *lo = std::min(*lo, p.vertices[i].z());
      *hi = std::max(*hi, p.vertices[i].z());
    }
  }
}

TEST(WalkingPersonTest, StandingPersonHasItsHeight) {
  for (double h : {1.6, 1.75, 1.9}) {
    std::vector<SurfacePolygon> polygons;
    MakePerson(0.0, h).AppendPolygons(0.0, &polygons);
    double lo, hi;
    ZRange(polygons, &lo, &hi);
    EXPECT_NEAR(hi, h, 0.01 * h);
    EXPECT_GE(lo, 0.0);
    EXPECT_LT(lo, 0.03);
  }
}

TEST(WalkingPersonTest, FeetStayOnTheFloorWhileWalking) {
  const WalkingPerson person = MakePerson(1.2);
  for (int k = 0; k < 60; ++k) {
    std::vector<SurfacePolygon> polygons;
    person.AppendPolygons(k / 30.0, &polygons);
    double lo, hi;
    ZRange(polygons, &lo, &hi);
    EXPECT_GE(lo, -1e-9) << "t=" << k / 30.0;
    EXPECT_LT(lo, 0.04) << "t=" << k / 30.0;
    EXPECT_GT(hi, 1.65);
  }
}

TEST(WalkingPersonTest, WalksAlongThePathAtItsSpeed) {
  const WalkingPerson person = MakePerson(1.2);
  // On the first straight segment (0,0) -> (4,0): x advances 1.2 m per second, heading +x.
  const Rigid3d a = person.BodyPose(0.5);
  const Rigid3d b = person.BodyPose(1.5);
  EXPECT_NEAR((b.translation() - a.translation()).norm(), 1.2, 1e-9);
  EXPECT_NEAR((b.rotation() * Vec3d::UnitX()).x(), 1.0, 1e-9);
}

// A person standing 1.75 m tall at distance d in front of a camera at half their height.
struct Framed {
  cv::Mat mask;
  cv::Mat depth;
  double f;
};

Framed StandingPersonAt(double d) {
  RoomOptions room;
  room.wall_texel = 0.02;
  room.furniture = false;
  Scene scene = BuildRoom(room, 1);
  std::mt19937 rng = MakeRng(1, Stream::kPeople);
  WalkingPerson::Options o;
  o.speed = 0.0;
  // Path point at the origin, heading -x, i.e. facing the camera on the -x side.
  AddDressedPerson(&scene, 5, WalkPath({{0.0, 0.0}, {-1.0, 0.0}}), o, &rng);
  scene.Finalize();
  const PinholeCamera camera = SimCamera(320, 240);
  Renderer::Options options;
  options.noise.enabled = false;
  Renderer renderer(camera, options);
  const Rigid3d pose = LookAt(Vec3d(-d, 0.0, 0.875), Vec3d(0.0, 0.0, 0.875));
  const RenderedFrame f = renderer.Render(scene, 0.0, pose, 0);
  return {f.instance == 5, f.depth, camera.fx()};
}

TEST(PersonMaskTest, MaskHasTheProjectedSizeOfThePerson) {
  const double height = 1.75;
  std::array<double, 2> areas{};
  const std::array<double, 2> distances = {2.5, 5.0};
  for (int k = 0; k < 2; ++k) {
    const Framed framed = StandingPersonAt(distances[k]);
    const cv::Rect box = cv::boundingRect(framed.mask);
    areas[k] = cv::countNonZero(framed.mask);
    // The silhouette's nearest parts are ~0.12 m closer than the body axis.
    const double at_axis = framed.f * height / distances[k];
    EXPECT_GT(box.height, 0.97 * at_axis);
    EXPECT_LT(box.height, 1.03 * framed.f * height / (distances[k] - 0.12));
    // A person is about a quarter as wide as tall; the silhouette fills part of its box.
    EXPECT_GT(box.width, 0.15 * box.height);
    EXPECT_LT(box.width, 0.4 * box.height);
    EXPECT_GT(areas[k], 0.3 * box.area());
    EXPECT_LT(areas[k], 0.8 * box.area());
    // Mask pixels carry the person's depth (distance minus at most the body's half depth).
    double zmin = 1e9, zmax = 0.0;
    for (int y = 0; y < framed.mask.rows; ++y) {
      for (int x = 0; x < framed.mask.cols; ++x) {
        if (!framed.mask.at<uchar>(y, x)) continue;
        zmin = std::min<double>(zmin, framed.depth.at<float>(y, x));
        zmax = std::max<double>(zmax, framed.depth.at<float>(y, x));
      }
    }
    EXPECT_GT(zmin, distances[k] - 0.25);
    EXPECT_LT(zmax, distances[k] + 0.25);
  }
  // Area falls with the square of the distance.
  EXPECT_NEAR(areas[0] / areas[1], 4.0, 0.4);
}

}  // namespace
}  // namespace dropd::sim
