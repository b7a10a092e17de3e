#include "dropd/sim/photo_scenarios.h"

#include <algorithm>

#include "dropd/core/errors.h"
#include "dropd/core/resource_paths.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/sim/handheld_motion.h"
#include "dropd/sim/trajectory_motion.h"
#include "dropd/sim/walk_motion.h"

namespace dropd::sim {
namespace {

constexpr int kPhotoFrames = 240;     // 8 s at 30 Hz
constexpr int kRotationFrames = 180;  // blurred frames cost five renders each

// fr1/xyz films a desk from about a metre; its recorded motion (+-0.25 m per axis) is replayed
// from a start pose that looks at the table, the monitor and the prints from 0.7-1.8 m.
constexpr double kDeskEyeX = -0.55;
constexpr double kDeskEyeZ = 1.35;
constexpr double kDeskTargetZ = 0.8;

std::filesystem::path DeskTrajectory(const ScenarioOptions& o) {
  if (!o.groundtruth.empty()) return o.groundtruth;
  const auto found = FindData(kPhotoDeskTrajectory);
  if (!found) {
    throw InputError(std::string("$DROPD_DATA/") + kPhotoDeskTrajectory,
                     "photo_desk replays TUM fr1/xyz's recorded motion: set DROPD_DATA to the "
                     "folder holding rgbd_dataset_freiburg1_xyz, or pass --groundtruth");
  }
  return *found;
}

HandheldMotion::Options Handheld(const std::string& name) {
  HandheldMotion::Options h;  // photo_room: static_room's motion
  if (name == "photo_people") {
    h.eye = Vec3d(-1.6, 0.0, 1.4);
    h.target = Vec3d(2.5, 0.0, 0.9);
    h.eye_amplitude = Vec3d(0.15, 0.15, 0.05);
    h.target_amplitude = Vec3d(0.2, 0.3, 0.1);
  } else if (name == "photo_rotation") {
    // Rotation-dominated: the look-at point sweeps the +x wall at 0.3-0.6 Hz, the eye moves 10 cm.
    h.eye = Vec3d(-1.0, 0.0, 1.45);
    h.eye_amplitude = Vec3d(0.1, 0.1, 0.04);
    h.target = Vec3d(3.0, 0.0, 1.3);
    h.target_amplitude = Vec3d(0.2, 1.6, 0.6);
    h.min_hz = 0.3;
    h.max_hz = 0.6;
    h.roll_amplitude = 0.15;
  } else if (name == "photo_low_parallax") {
    // Pans across the +x wall from 4 m with 3 cm of translation: almost no parallax.
    h.eye = Vec3d(-1.0, 0.0, 1.45);
    h.eye_amplitude = Vec3d(0.03, 0.03, 0.01);
    h.tremor_amplitude = 0.001;
    h.target = Vec3d(3.0, 0.0, 1.3);
    h.target_amplitude = Vec3d(0.1, 1.2, 0.45);
  }
  return h;
}

}  // namespace

std::vector<std::string> PhotoScenarioNames() {
  return {"photo_room",     "photo_desk",   "photo_corridor",
          "photo_rotation", "photo_people", "photo_low_parallax"};
}

bool IsPhotoScenario(const std::string& name) {
  const auto names = PhotoScenarioNames();
  return std::find(names.begin(), names.end(), name) != names.end();
}

std::unique_ptr<CameraMotion> MakePhotoMotion(const ScenarioOptions& o) {
  if (o.name == "photo_desk") {
    const std::filesystem::path file = DeskTrajectory(o);
    const Vec3d eye(kDeskEyeX, 0.0, kDeskEyeZ);
    const Vec3d target(1.0, 0.0, kDeskTargetZ);
    return std::make_unique<TrajectoryMotion>(io::ReadTumTrajectory(file), LookAt(eye, target),
                                              file.string());
  }
  if (o.name == "photo_corridor") {
    WalkMotion::Options w;
    w.duration = PhotoScenarioFrames(o.name) / o.fps;
    return std::make_unique<WalkMotion>(w, o.seed, o.name);
  }
  return std::make_unique<HandheldMotion>(Handheld(o.name), o.seed, o.name);
}

int PhotoScenarioFrames(const std::string& name) {
  return name == "photo_rotation" ? kRotationFrames : kPhotoFrames;
}

bool PhotoScenarioBlur(const std::string& name) { return name == "photo_rotation"; }

bool PhotoScenarioPeople(const std::string& name) { return name == "photo_people"; }

}  // namespace dropd::sim
