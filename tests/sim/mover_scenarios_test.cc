// The scenarios of issue 14: rigid movers no class covers, people who stand still, a person the
// segmenter misses.

#include "dropd/sim/mover_scenarios.h"

#include <gtest/gtest.h>

#include <opencv2/core.hpp>

#include "dropd/sim/mover_builder.h"
#include "sim/photo_test_env.h"

namespace dropd::sim {
namespace {

constexpr std::uint16_t kFirstMover = 50;
constexpr std::uint16_t kFirstFurniture = 100;

Scenario Make(const std::string& name) {
  ScenarioOptions o;
  o.name = name;
  o.width = 160;
  o.height = 120;
  return MakeScenario(o);
}

// Share of the image the movers cover.
double MoverCoverage(const RenderedFrame& f) {
  const cv::Mat movers = (f.instance >= kFirstMover) & (f.instance < kFirstFurniture);
  return static_cast<double>(cv::countNonZero(movers)) / movers.total();
}

TEST(MoverScenariosTest, CratesCrossTheViewAndMoveRigidly) {
  DROPD_REQUIRE_PHOTOS();
  Scenario s = Make("unlisted_movers");
  ASSERT_EQ(s.scene.movers().size(), 4u);
  Renderer renderer(s.camera, s.render);
  double max_coverage = 0.0;
  for (int i = 0; i < s.num_frames; i += 10) {
    const RenderedFrame f = renderer.Render(s.scene, *s.motion, s.FrameTime(i), 1.0 / s.fps, i);
    max_coverage = std::max(max_coverage, MoverCoverage(f));
  }
  // "Up to ~40 % of the image".
  EXPECT_GT(max_coverage, 0.3);
  EXPECT_LT(max_coverage, 0.6);
  // A mover's polygons keep their shape: distances between its vertices do not change.
  const MovingObject& cart = s.scene.movers().front();
  std::vector<SurfacePolygon> a, b;
  cart.AppendPolygons(0.0, &a);
  cart.AppendPolygons(1.7, &b);
  ASSERT_EQ(a.size(), b.size());
  EXPECT_NEAR((a[0].vertices[0] - a[1].vertices[2]).norm(),
              (b[0].vertices[0] - b[1].vertices[2]).norm(), 1e-9);
  EXPECT_GT((a[0].vertices[0] - b[0].vertices[0]).norm(), 0.1);
  for (const SceneInstance& instance : s.scene.instances()) {
    if (instance.id >= kFirstMover && instance.id < kFirstFurniture && instance.name != "chair") {
      EXPECT_EQ(instance.coco_class, kNoCocoClass);
    }
  }
}

TEST(MoverScenariosTest, ReferenceHasTheSameCameraAndNoMovers) {
  DROPD_REQUIRE_PHOTOS();
  const Scenario movers = Make("unlisted_movers");
  const Scenario reference = Make("unlisted_movers_reference");
  EXPECT_TRUE(reference.scene.movers().empty());
  EXPECT_EQ(reference.scene.people().size(), movers.scene.people().size());
  for (double t : {0.0, 3.3, 9.0}) {
    EXPECT_LT(movers.motion->PoseAt(t).DistanceTo(reference.motion->PoseAt(t)), 1e-12);
  }
}

TEST(MoverScenariosTest, StandingPeopleStayAndTheMissedPersonHasNoClass) {
  const Scenario standing = Make("static_people");
  ASSERT_EQ(standing.scene.people().size(), 4u);
  int still = 0;
  for (const WalkingPerson& p : standing.scene.people()) {
    still += p.BodyPose(0.0).DistanceTo(p.BodyPose(5.0)) < 1e-9;
  }
  EXPECT_EQ(still, 3);
  const Scenario missed = Make("missed_people");
  int unlabelled = 0;
  for (const SceneInstance& instance : missed.scene.instances()) {
    unlabelled += instance.id < kFirstMover && instance.coco_class == kNoCocoClass;
  }
  EXPECT_EQ(unlabelled, 1);
}

}  // namespace
}  // namespace dropd::sim
