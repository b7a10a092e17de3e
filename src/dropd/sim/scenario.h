#pragma once

// Named synthetic test scenarios: a furnished room (room_builder.h), optional walking people, a
// camera motion and render settings, all derived from one seed. These are what the whole system is
// tested and benchmarked on:
//   static_room     hand-held camera in the textured room, no people
//   walking_people  little camera motion, three people walking close by (like TUM fr3/walking_xyz)
//   loop_room       the camera circles the table and returns to its start (loop closure)
//   low_texture     static_room's motion in a room of plain surfaces
//   fast_motion     fast hand-held motion with motion blur
//   pure_rotation   rotation about a fixed centre, no parallax
//   tum_replay      a recorded TUM groundtruth trajectory replayed in the room
//   photo_*         the room with real photographs as textures (photo_scenarios.h)

#include <cstdint>
#include <filesystem>
#include <memory>
#include <optional>
#include <string>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/sim/camera_motion.h"
#include "dropd/sim/photo_library.h"
#include "dropd/sim/renderer.h"
#include "dropd/sim/scene.h"

namespace dropd::sim {

// How dropped-out frames look: a flat grey image, or a blur strong enough to leave no corners.
enum class FrameDropout { kBlank, kBlur };

struct ScenarioOptions {
  std::string name = "static_room";
  int frames = 0;  // 0: the scenario's default length
  std::uint64_t seed = 1;
  int width = 640;
  int height = 480;
  std::optional<bool> motion_blur;  // unset: the scenario's default (on for fast_motion only)
  bool image_noise = true;
  std::filesystem::path groundtruth;  // tum_replay (required), photo_desk (default: fr1/xyz's)
  std::filesystem::path photo_dir = kDefaultPhotoDir;  // sim.photo_dir: photos of photo_* scenes
  double fps = 30.0;
  double start_timestamp = 1.0e9;  // seconds, timestamp of frame 0
  // Forced tracking loss: frames [dropout_start, dropout_start + dropout_frames) get a degraded
  // colour image (depth, masks and groundtruth stay exact), to test relocalisation.
  int dropout_start = 0;
  int dropout_frames = 0;     // 0 = no dropout
  FrameDropout dropout_mode = FrameDropout::kBlank;

  void Check() const;
};

struct Scenario {
  std::string name;
  Scene scene;  // finalised
  std::unique_ptr<CameraMotion> motion;
  PinholeCamera camera;
  Renderer::Options render;
  int num_frames = 0;
  double fps = 30.0;
  double start_timestamp = 1.0e9;
  std::uint64_t seed = 1;
  int dropout_start = 0;
  int dropout_frames = 0;
  FrameDropout dropout_mode = FrameDropout::kBlank;

  bool DroppedOut(int index) const {
    return index >= dropout_start && index < dropout_start + dropout_frames;
  }

  // Seconds since the start, the time the motion and the people are evaluated at.
  double FrameTime(int index) const { return index / fps; }
  // Dataset timestamp of a frame, rounded to microseconds so that it prints exactly with the six
  // decimals of TUM file names and lists.
  double TimestampOf(int index) const;
};

// Throws ConfigError for an unknown name or invalid options, InputError for an unreadable
// groundtruth file.
Scenario MakeScenario(const ScenarioOptions& options);
std::vector<std::string> ScenarioNames();

// The simulator's camera at any resolution: 640x480 with fx = fy = 525, cx = 319.5, cy = 239.5,
// scaled with the width (pixel centres kept at the image centre).
PinholeCamera SimCamera(int width, int height);

}  // namespace dropd::sim
