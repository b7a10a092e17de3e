#pragma once

// The photo_* scenarios: the furnished room with real photographs on its walls, screen, window and
// table (photo_decor.h), seen the ways that stress a monocular depth network's shape errors:
//   photo_room          hand-held, static_room's view of the +x wall (pictures, shelf, cabinet)
//   photo_desk          desk close-up replaying the recorded hand-held motion of TUM fr1/xyz
//   photo_corridor      walking forward along the -y wall of pictures (long depth range)
//   photo_rotation      fast hand-held rotation, little translation, motion blur
//   photo_people        walking_people's camera and people in front of the +x wall's pictures
//   photo_low_parallax  the camera pans and tilts but translates by a few centimetres only
// scenario.cc builds them; this file holds what differs from the other scenarios.

#include <memory>
#include <string>
#include <vector>

#include "dropd/sim/camera_motion.h"
#include "dropd/sim/scenario.h"

namespace dropd::sim {

inline constexpr const char* kPhotoDeskTrajectory = "rgbd_dataset_freiburg1_xyz/groundtruth.txt";

std::vector<std::string> PhotoScenarioNames();
bool IsPhotoScenario(const std::string& name);

// The camera motion of a photo scenario. photo_desk replays options.groundtruth, or when that is
// empty $DROPD_DATA/rgbd_dataset_freiburg1_xyz/groundtruth.txt (InputError naming it if missing).
std::unique_ptr<CameraMotion> MakePhotoMotion(const ScenarioOptions& options);

// Frames when ScenarioOptions::frames is 0: short sequences, so the suite runs in minutes.
int PhotoScenarioFrames(const std::string& name);
// Whether motion blur is on by default.
bool PhotoScenarioBlur(const std::string& name);
// Whether the scenario has walking people (those of walking_people).
bool PhotoScenarioPeople(const std::string& name);

}  // namespace dropd::sim
