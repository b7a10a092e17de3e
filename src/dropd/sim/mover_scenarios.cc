#include "dropd/sim/mover_scenarios.h"

#include <algorithm>
#include <numbers>

#include "dropd/sim/mover_builder.h"
#include "dropd/sim/people_builder.h"
#include "dropd/sim/seeding.h"

namespace dropd::sim {
namespace {

constexpr int kMoverFrames = 300;
constexpr std::uint16_t kFirstMoverInstance = 50;  // people below, furniture from 100
// Crate photos: strong corners and no people in them (a person would be masked as a person).
const std::vector<std::string> kCratePhotos = {"graf3.png", "board.jpg",    "baboon.jpg",
                                               "stuff.jpg", "smarties.png", "graf1.png"};

struct PersonSpec {
  std::vector<Vec2d> path;
  double speed;
  double start_offset;
  double height;
  bool labelled;  // false: its instance has no class (the segmenter misses it)
};

// walking_people's lane 0.6-0.8 m in front of the camera and its loop round the table.
const PersonSpec kLaneWalker{
    {{-0.95, -1.35}, {-0.95, 1.35}, {-0.8, 1.35}, {-0.8, -1.35}}, 1.0, 0.0, 1.78, true};
const PersonSpec kTableWalker{
    {{-0.2, -0.95}, {1.82, -0.95}, {1.82, 0.95}, {-0.2, 0.95}}, 0.8, 3.0, 1.70, true};

// People standing still (speed 0) facing the camera (-x): the path's first leg points along -x.
PersonSpec Standing(double x, double y, double height) {
  return {{{x, y}, {x - 0.5, y}}, 0.0, 0.0, height, true};
}

std::vector<PersonSpec> People(const std::string& name) {
  if (name == "static_people") {
    return {kLaneWalker, Standing(-0.2, 0.75, 1.72), Standing(1.95, -0.7, 1.80),
            Standing(2.2, 0.65, 1.65)};
  }
  if (name == "missed_people") {
    PersonSpec missed = kTableWalker;
    missed.labelled = false;
    return {kLaneWalker, missed};
  }
  return {kLaneWalker};
}

void AddPeople(const ScenarioOptions& options, Scene* scene) {
  std::mt19937 rng = MakeRng(options.seed, Stream::kPeople);
  std::uint16_t id = 1;
  for (const PersonSpec& spec : People(options.name)) {
    WalkingPerson::Options p;
    p.speed = spec.speed;
    p.start_offset = spec.start_offset;
    p.height = spec.height;
    AddDressedPerson(scene, id, WalkPath(spec.path), p, &rng);
    if (!spec.labelled) {
      // AddDressedPerson registered it as a person; a missed person is in the masks without a
      // class, i.e. background to every class list.
      scene->SetInstanceClass(id, kNoCocoClass);
    }
    ++id;
  }
}

void AddMovers(const ScenarioOptions& options, Scene* scene) {
  PhotoLibrary photos({options.photo_dir});
  MoverLook look;
  look.photos = &photos;
  look.photo_files = kCratePhotos;
  look.seed = options.seed;
  std::uint16_t id = kFirstMoverInstance;
  // Two carts of crates, one behind the other, sliding across the view between the person's lane
  // and the table: 0.5 x 0.6 x 1.3 m each, up to 1.2 m/s.
  const Vec3d cart(0.4, 0.6, 1.3);
  for (int k = 0; k < 2; ++k) {
    MovingObject::Motion m;
    m.origin_from = Vec3d(-0.35, -1.7 + 0.8 * k, 0.0);
    m.origin_to = Vec3d(-0.35, 0.9 + 0.8 * k, 0.0);
    m.period = 7.0;
    m.phase = 0.15;
    AddCart(scene, id++, cart, m, look);
  }
  // A door near the +x wall swinging open by 80 degrees and closed again.
  MovingObject::Motion door;
  door.origin_from = door.origin_to = Vec3d(2.75, -1.6, 0.0);
  door.yaw_from = 0.0;
  door.yaw_swing = 80.0 * std::numbers::pi / 180.0;
  door.period = 5.0;
  AddDoor(scene, id++, 0.9, 2.0, door, look);
  // A chair pushed to and fro behind the table, turning as it goes.
  MovingObject::Motion chair;
  chair.origin_from = Vec3d(2.05, -1.0, 0.0);
  chair.origin_to = Vec3d(2.05, 1.0, 0.0);
  chair.yaw_from = std::numbers::pi;
  chair.yaw_swing = 0.8;
  chair.period = 6.0;
  chair.phase = 0.4;
  AddChair(scene, id++, chair, look);
}

}  // namespace

std::vector<std::string> MoverScenarioNames() {
  return {"unlisted_movers", "unlisted_movers_reference", "static_people", "missed_people"};
}

bool IsMoverScenario(const std::string& name) {
  const auto names = MoverScenarioNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

int MoverScenarioFrames(const std::string& /*name*/) { return kMoverFrames; }

void AddMoverScenarioContent(const ScenarioOptions& options, Scene* scene) {
  AddPeople(options, scene);
  if (options.name == "unlisted_movers") AddMovers(options, scene);
}

}  // namespace dropd::sim
