#pragma once

// A light synthetic world for back-end tests: random landmarks on the walls of a room, each with a
// random 256-bit descriptor, observed by a moving pinhole camera with pixel and depth noise. It
// produces the front end's FeatureFrames directly, so tracking and mapping are tested without
// images or networks, against exactly known poses.

#include <functional>
#include <random>
#include <vector>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/frontend/feature_frame.h"
#include "dropd/io/trajectory.h"
#include "dropd/slam/descriptor.h"
#include "dropd/slam/vocabulary.h"

namespace dropd::testing {

struct SyntheticWorldOptions {
  int num_points = 20000;
  double room_half_size = 3.0;   // walls at x,y = +-half, floor/ceiling at z = +-height/2
  double room_height = 3.0;
  double pixel_noise = 0.5;      // px std
  double depth_noise_rel = 0.0;  // relative depth noise std
  int descriptor_bit_flips = 8;  // per observation
  int max_features = 1000;
  double outlier_fraction = 0.0;  // keypoints with random descriptors at random places
  // The second half of the landmarks repeats the descriptors of the first half at unrelated
  // places: appearance alone then suggests false loops everywhere.
  bool twin_descriptors = false;
  uint32_t seed = 42;
  // A monocular network instead of a sensor: each keypoint reports depth_model(p_world, p_cam)
  // (before depth_noise_rel) and frames are marked depth_is_sensor = false. Empty = sensor.
  std::function<double(const Vec3d& p_world, const Vec3d& p_cam)> depth_model;
};

class SyntheticWorld {
 public:
  explicit SyntheticWorld(const SyntheticWorldOptions& options);

  const PinholeCamera& camera() const { return camera_; }
  const std::vector<Vec3d>& points() const { return points_; }

  // A smooth trajectory inside the room: the camera moves on a small ellipse and yaws slowly.
  static io::Trajectory MakeTrajectory(int frames, double fps, double radius, double yaw_rate);
  // Out and back: the camera moves `distance` along the room's x axis and returns to its start,
  // yawing by up to +-yaw_amplitude, so the last frames revisit the first ones' view.
  static io::Trajectory MakeOutAndBack(int frames, double fps, double distance, double yaw_amplitude);
  // The camera yaws by `total_yaw` while moving once around a circle of `radius`: with a total yaw
  // above 2 pi the last frames see what the first ones saw, after views of every other wall (a
  // loop); with pi they end up facing the opposite wall.
  static io::Trajectory MakeTurn(int frames, double fps, double total_yaw, double radius);

  frontend::FeatureFrame Observe(std::size_t index, const io::StampedPose& pose);

 private:
  SyntheticWorldOptions options_;
  PinholeCamera camera_;
  std::vector<Vec3d> points_;
  std::vector<std::array<uint8_t, 32>> descriptors_;
  std::vector<float> angles_;
  std::mt19937 rng_;
};

// A uniformly random 256-bit descriptor, and a copy of one with `bits` random bits flipped (the
// same bit may be drawn twice).
slam::Descriptor RandomDescriptor(std::mt19937& rng);
slam::Descriptor Flip(slam::Descriptor d, int bits, std::mt19937& rng);

// A small vocabulary (k = 10, L = 3) trained on frames of the default synthetic world, built once
// per test process, so back-end tests get place recognition without the default vocabulary.
std::shared_ptr<const slam::Vocabulary> SyntheticVocabulary();

}  // namespace dropd::testing
