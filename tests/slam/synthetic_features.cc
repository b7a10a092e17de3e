#include "synthetic_features.h"

#include <algorithm>
#include <numeric>

#include "dropd/core/so3.h"

namespace dropd::testing {

SyntheticWorld::SyntheticWorld(const SyntheticWorldOptions& options)
    : options_(options), camera_(640, 480, 525.0, 525.0, 319.5, 239.5), rng_(options.seed) {
  std::uniform_real_distribution<double> u(-1.0, 1.0);
  std::uniform_int_distribution<int> wall(0, 5);
  std::uniform_int_distribution<int> byte(0, 255);
  std::uniform_real_distribution<float> angle(0.0f, 360.0f);
  const double h = options.room_half_size;
  const double zh = options.room_height / 2;
  for (int i = 0; i < options.num_points; ++i) {
    Vec3d p;
    switch (wall(rng_)) {
      case 0: p = {h, u(rng_) * h, u(rng_) * zh}; break;
      case 1: p = {-h, u(rng_) * h, u(rng_) * zh}; break;
      case 2: p = {u(rng_) * h, h, u(rng_) * zh}; break;
      case 3: p = {u(rng_) * h, -h, u(rng_) * zh}; break;
      case 4: p = {u(rng_) * h, u(rng_) * h, zh}; break;
      default: p = {u(rng_) * h, u(rng_) * h, -zh}; break;
    }
    points_.push_back(p);
    std::array<uint8_t, 32> d;
    for (auto& b : d) b = static_cast<uint8_t>(byte(rng_));
    descriptors_.push_back(d);
    angles_.push_back(angle(rng_));
  }
  if (options.twin_descriptors) {
    const std::size_t half = points_.size() / 2;
    for (std::size_t i = half; i < 2 * half; ++i) {
      descriptors_[i] = descriptors_[i - half];
      angles_[i] = angles_[i - half];
    }
  }
}

io::Trajectory SyntheticWorld::MakeTurn(int frames, double fps, double total_yaw, double radius) {
  io::Trajectory trajectory;
  const Mat3d look = (Mat3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  for (int i = 0; i < frames; ++i) {
    const double s = static_cast<double>(i) / (frames - 1);
    const Vec3d position(radius * (std::cos(2 * M_PI * s) - 1.0), radius * std::sin(2 * M_PI * s), 0.0);
    trajectory.push_back({1000.0 + i / fps, Rigid3d(so3::Exp(Vec3d(0, 0, total_yaw * s)) * look, position)});
  }
  return trajectory;
}

io::Trajectory SyntheticWorld::MakeOutAndBack(int frames, double fps, double distance,
                                              double yaw_amplitude) {
  io::Trajectory trajectory;
  const Mat3d look = (Mat3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
  for (int i = 0; i < frames; ++i) {
    const double phase = 2.0 * M_PI * i / (frames - 1);  // 0 .. 2 pi: out and back
    const double s = 0.5 * (1.0 - std::cos(phase));       // 0 -> 1 -> 0, smooth at both ends
    const Vec3d position(-0.5 * distance + distance * s, 0.3 * std::sin(phase), 0.05 * std::sin(2 * phase));
    const Mat3d yaw = so3::Exp(Vec3d(0, 0, yaw_amplitude * std::sin(phase)));
    trajectory.push_back({1000.0 + i / fps, Rigid3d(yaw * look, position)});
  }
  return trajectory;
}

io::Trajectory SyntheticWorld::MakeTrajectory(int frames, double fps, double radius,
                                              double yaw_rate) {
  io::Trajectory trajectory;
  for (int i = 0; i < frames; ++i) {
    const double t = i / fps;
    const Vec3d position(radius * std::cos(0.5 * t), 0.6 * radius * std::sin(0.7 * t),
                         0.1 * std::sin(1.3 * t));
    // Camera looks along +x of the room rotated by the yaw; optical axis z_cam -> world x.
    const Mat3d look = (Mat3d() << 0, 0, 1, -1, 0, 0, 0, -1, 0).finished();
    const Mat3d yaw = so3::Exp(Vec3d(0, 0, yaw_rate * t + 0.1 * std::sin(t)));
    const Mat3d pitch = so3::Exp(Vec3d(0.05 * std::sin(0.9 * t), 0, 0));
    trajectory.push_back({1000.0 + t, Rigid3d(yaw * look * pitch, position)});
  }
  return trajectory;
}

frontend::FeatureFrame SyntheticWorld::Observe(std::size_t index, const io::StampedPose& pose) {
  frontend::FeatureFrame frame;
  frame.index = index;
  frame.timestamp = pose.timestamp;
  frame.depth_is_sensor = !options_.depth_model;
  frame.depth_source = options_.depth_model ? "synthetic network" : "synthetic";
  const Rigid3d T_cam_world = pose.T_world_cam.Inverse();
  std::normal_distribution<double> pixel_noise(0.0, options_.pixel_noise);
  std::normal_distribution<double> depth_noise(0.0, 1.0);
  std::uniform_int_distribution<int> bit(0, 255);
  std::vector<int> visible;
  for (int i = 0; i < static_cast<int>(points_.size()); ++i) {
    const Vec3d p = T_cam_world * points_[i];
    if (p.z() < 0.2) continue;
    const Vec2d px = camera_.ProjectUndistorted(p);
    if (camera_.InImage(px, 2.0)) visible.push_back(i);
  }
  std::shuffle(visible.begin(), visible.end(), rng_);
  if (static_cast<int>(visible.size()) > options_.max_features) visible.resize(options_.max_features);
  std::sort(visible.begin(), visible.end());
  const int outliers = static_cast<int>(options_.outlier_fraction * visible.size());
  std::vector<std::array<uint8_t, 32>> rows;
  for (int i : visible) {
    const Vec3d p = T_cam_world * points_[i];
    Vec2d px = camera_.ProjectUndistorted(p) + Vec2d(pixel_noise(rng_), pixel_noise(rng_));
    auto d = descriptors_[i];
    for (int k = 0; k < options_.descriptor_bit_flips; ++k) {
      const int b = bit(rng_);
      d[b / 8] ^= static_cast<uint8_t>(1u << (b % 8));
    }
    frame.keypoints.emplace_back(cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())),
                                 7.0f, angles_[i], 1.0f, 0);
    frame.undistorted.push_back(px);
    const double z = options_.depth_model ? options_.depth_model(points_[i], p) : p.z();
    const double depth = z * (1.0 + options_.depth_noise_rel * depth_noise(rng_));
    frame.depths.push_back(depth);
    frame.points_cam.push_back(camera_.BackprojectUndistorted(px, depth));
    rows.push_back(d);
  }
  std::uniform_real_distribution<double> ux(0.0, 639.0), uy(0.0, 479.0), uz(0.5, 5.0);
  for (int k = 0; k < outliers; ++k) {
    const Vec2d px(ux(rng_), uy(rng_));
    std::array<uint8_t, 32> d;
    for (auto& b : d) b = static_cast<uint8_t>(bit(rng_));
    frame.keypoints.emplace_back(cv::Point2f(static_cast<float>(px.x()), static_cast<float>(px.y())),
                                 7.0f, 0.0f, 1.0f, 0);
    frame.undistorted.push_back(px);
    const double depth = uz(rng_);
    frame.depths.push_back(depth);
    frame.points_cam.push_back(camera_.BackprojectUndistorted(px, depth));
    rows.push_back(d);
  }
  frame.descriptors = cv::Mat(static_cast<int>(rows.size()), 32, CV_8UC1);
  for (std::size_t r = 0; r < rows.size(); ++r) {
    std::copy(rows[r].begin(), rows[r].end(), frame.descriptors.ptr<uint8_t>(static_cast<int>(r)));
  }
  frame.num_detected = static_cast<int>(rows.size());
  return frame;
}

std::shared_ptr<const slam::Vocabulary> SyntheticVocabulary() {
  static const std::shared_ptr<const slam::Vocabulary> vocabulary = [] {
    SyntheticWorldOptions options;
    options.seed = 1234;  // other landmarks than the tests' worlds: a generic vocabulary
    SyntheticWorld world(options);
    const io::Trajectory trajectory = SyntheticWorld::MakeTrajectory(300, 30.0, 0.8, 0.6);
    std::vector<std::vector<slam::Descriptor>> documents;
    for (std::size_t i = 0; i < trajectory.size(); i += 15) {
      documents.push_back(slam::DescriptorsFromMat(world.Observe(i, trajectory[i]).descriptors));
    }
    slam::VocabularyOptions vocabulary_options;
    vocabulary_options.branching = 10;
    vocabulary_options.levels = 3;
    return std::make_shared<const slam::Vocabulary>(slam::Vocabulary::Train(documents, vocabulary_options));
  }();
  return vocabulary;
}

slam::Descriptor RandomDescriptor(std::mt19937& rng) {
  slam::Descriptor d;
  for (auto& w : d.words) w = (static_cast<uint64_t>(rng()) << 32) | rng();
  return d;
}

slam::Descriptor Flip(slam::Descriptor d, int bits, std::mt19937& rng) {
  for (int i = 0; i < bits; ++i) {
    const int b = static_cast<int>(rng() % 256);
    d.words[b >> 6] ^= uint64_t{1} << (b & 63);
  }
  return d;
}

}  // namespace dropd::testing
