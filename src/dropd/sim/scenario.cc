#include "dropd/sim/scenario.h"

#include <algorithm>
#include <cmath>

#include "dropd/core/errors.h"
#include "dropd/io/tum_trajectory_io.h"
#include "dropd/sim/handheld_motion.h"
#include "dropd/sim/loop_motion.h"
#include "dropd/sim/mover_scenarios.h"
#include "dropd/sim/people_builder.h"
#include "dropd/sim/photo_decor.h"
#include "dropd/sim/photo_scenarios.h"
#include "dropd/sim/room_builder.h"
#include "dropd/sim/rotation_motion.h"
#include "dropd/sim/seeding.h"
#include "dropd/sim/trajectory_motion.h"

namespace dropd::sim {
namespace {

constexpr int kReferenceWidth = 640;
constexpr double kReferenceFocal = 525.0;
constexpr int kDefaultFrames = 300;
constexpr int kWalkingFrames = 450;
constexpr double kLoopRevisitFraction = 1.15;  // loop_room renders this many loops
constexpr int kBlurSamples = 5;
constexpr int kMinSize = 16;
constexpr int kMaxSize = 8192;
constexpr double kMicrosPerSecond = 1.0e6;

struct PersonSpec {
  std::vector<Vec2d> path;
  double speed;
  double start_offset;
  double height;
};

// Routes in the free space of the room (RoomLayout) that never come within reach of each other,
// the furniture or the camera: one lane crossing the view 0.6-0.8 m in front of the
// walking_people camera, one loop around the table. Two people, as in TUM fr3/walking_*.
std::vector<PersonSpec> WalkingPeople() {
  return {{{{-0.95, -1.35}, {-0.95, 1.35}, {-0.8, 1.35}, {-0.8, -1.35}}, 1.0, 0.0, 1.78},
          {{{-0.2, -0.95}, {1.82, -0.95}, {1.82, 0.95}, {-0.2, 0.95}}, 0.8, 3.0, 1.70}};
}

std::unique_ptr<CameraMotion> MakeMotion(const std::string& name, const ScenarioOptions& o) {
  if (IsPhotoScenario(name)) return MakePhotoMotion(o);
  if (name == "loop_room") return std::make_unique<LoopMotion>(LoopMotion::Options{}, o.seed);
  if (name == "pure_rotation") {
    return std::make_unique<RotationMotion>(RotationMotion::Options{}, o.seed);
  }
  HandheldMotion::Options h;
  if (name == "walking_people" || IsMoverScenario(name)) {
    h.eye = Vec3d(-1.6, 0.0, 1.4);
    h.target = Vec3d(2.5, 0.0, 0.9);
    h.eye_amplitude = Vec3d(0.15, 0.15, 0.05);
    h.target_amplitude = Vec3d(0.2, 0.3, 0.1);
  } else if (name == "fast_motion") {
    h.eye = Vec3d(-1.0, 0.2, 1.45);
    h.eye_amplitude = Vec3d(0.35, 0.35, 0.1);
    h.target_amplitude = Vec3d(1.4, 1.6, 0.5);
    h.min_hz = 0.35;
    h.max_hz = 0.8;
    h.roll_amplitude = 0.2;
  }
  if (name == "tum_replay") {
    if (o.groundtruth.empty()) {
      throw ConfigError("sim.groundtruth", "tum_replay needs a groundtruth file (--groundtruth)");
    }
    return std::make_unique<TrajectoryMotion>(io::ReadTumTrajectory(o.groundtruth),
                                              LookAt(h.eye, h.target), o.groundtruth.string());
  }
  return std::make_unique<HandheldMotion>(h, o.seed, name);
}

int DefaultFrames(const std::string& name, const CameraMotion& motion, double fps) {
  if (name == "walking_people") return kWalkingFrames;
  if (IsPhotoScenario(name)) return PhotoScenarioFrames(name);
  if (IsMoverScenario(name)) return MoverScenarioFrames(name);
  if (name == "loop_room") {
    const auto& loop = static_cast<const LoopMotion&>(motion);
    return static_cast<int>(std::ceil(kLoopRevisitFraction * loop.period() * fps));
  }
  if (name == "tum_replay") return static_cast<int>(std::floor(motion.Duration() * fps)) + 1;
  return kDefaultFrames;
}

}  // namespace

void ScenarioOptions::Check() const {
  const auto names = ScenarioNames();
  if (std::find(names.begin(), names.end(), name) == names.end()) {
    std::string list;
    for (const std::string& n : names) list += (list.empty() ? "" : ", ") + n;
    throw ConfigError("sim.scenario", "unknown scenario '" + name + "' (known: " + list + ")");
  }
  if (frames < 0) throw ConfigError("sim.frames", "must be >= 0 (0 = scenario default)");
  if (width < kMinSize || height < kMinSize || width > kMaxSize || height > kMaxSize) {
    throw ConfigError("sim.size", "width and height must be in [16, 8192]");
  }
  if (!(fps > 0.0)) throw ConfigError("sim.fps", "must be positive");
  if ((IsPhotoScenario(name) || IsMoverScenario(name)) && photo_dir.empty()) {
    throw ConfigError("sim.photo_dir", "photo scenarios need a folder of photos");
  }
  if (dropout_start < 0 || dropout_frames < 0) {
    throw ConfigError("sim.dropout", "start and frame count must be >= 0");
  }
  if (!(start_timestamp >= 0.0) || !std::isfinite(start_timestamp)) {
    throw ConfigError("sim.start_timestamp", "must be finite and >= 0");
  }
}

std::vector<std::string> ScenarioNames() {
  std::vector<std::string> names = {"static_room", "walking_people", "loop_room", "low_texture",
                                    "fast_motion", "pure_rotation",  "tum_replay"};
  for (const std::string& name : PhotoScenarioNames()) names.push_back(name);
  for (const std::string& name : MoverScenarioNames()) names.push_back(name);
  return names;
}

double Scenario::TimestampOf(int index) const {
  return std::round((start_timestamp + FrameTime(index)) * kMicrosPerSecond) / kMicrosPerSecond;
}

PinholeCamera SimCamera(int width, int height) {
  const double f = kReferenceFocal * width / kReferenceWidth;
  return PinholeCamera(width, height, f, f, 0.5 * width - 0.5, 0.5 * height - 0.5);
}

Scenario MakeScenario(const ScenarioOptions& options) {
  options.Check();
  Scenario s;
  s.name = options.name;
  s.seed = options.seed;
  s.fps = options.fps;
  s.start_timestamp = options.start_timestamp;
  s.dropout_start = options.dropout_start;
  s.dropout_frames = options.dropout_frames;
  s.dropout_mode = options.dropout_mode;
  s.camera = SimCamera(options.width, options.height);
  s.motion = MakeMotion(options.name, options);

  RoomOptions room;
  room.rich_texture = options.name != "low_texture";
  // Texture detail follows the camera resolution: below 640 pixels wide, finer texels than a
  // pixel's footprint would only cost memory and build time.
  const double texel_scale = std::max(1.0, static_cast<double>(kReferenceWidth) / options.width);
  room.wall_texel *= texel_scale;
  room.furniture_texel *= texel_scale;
  s.scene = BuildRoom(room, options.seed);
  if (IsPhotoScenario(options.name)) {
    PhotoLibrary library({options.photo_dir});
    AddPhotos(&s.scene, &library, PhotoDecor(room.layout));
  }
  if (options.name == "walking_people" || PhotoScenarioPeople(options.name)) {
    std::mt19937 rng = MakeRng(options.seed, Stream::kPeople);
    std::uint16_t id = 1;
    for (const PersonSpec& spec : WalkingPeople()) {
      WalkingPerson::Options p;
      p.speed = spec.speed;
      p.start_offset = spec.start_offset;
      p.height = spec.height;
      AddDressedPerson(&s.scene, id++, WalkPath(spec.path), p, &rng);
    }
  }
  if (IsMoverScenario(options.name)) AddMoverScenarioContent(options, &s.scene);
  s.scene.Finalize();

  const bool blur = options.motion_blur.value_or(options.name == "fast_motion" ||
                                                 PhotoScenarioBlur(options.name));
  s.render.blur_samples = blur ? kBlurSamples : 1;
  s.render.noise.enabled = options.image_noise;
  s.num_frames =
      options.frames > 0 ? options.frames : DefaultFrames(options.name, *s.motion, options.fps);
  if (std::isfinite(s.motion->Duration())) {  // a replayed recording ends
    const int available = static_cast<int>(std::floor(s.motion->Duration() * options.fps)) + 1;
    s.num_frames = std::min(s.num_frames, available);
  }
  return s;
}

}  // namespace dropd::sim
