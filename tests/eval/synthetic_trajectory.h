#pragma once

// Synthetic trajectories with known answers for the evaluator tests (eval and app): a smooth 3D
// path that spans all three axes (never degenerate for alignment), seeded noise, and exact
// similarity transforms of whole trajectories.

#include <cmath>
#include <random>

#include "dropd/core/sim3d.h"
#include "dropd/core/so3.h"
#include "dropd/io/trajectory.h"

namespace dropd::testing {

// n poses at `rate` Hz from t0: a Lissajous-like path of about a metre with a slowly turning
// camera, like a hand-held sequence.
inline io::Trajectory MakeTrajectory(int n, double rate = 30.0, Timestamp t0 = 1305031102.0) {
  io::Trajectory trajectory;
  for (int i = 0; i < n; ++i) {
    const double s = static_cast<double>(i) / rate;
    const Vec3d p(0.8 * std::sin(0.9 * s), 0.5 * std::sin(1.3 * s + 0.4),
                  1.5 + 0.3 * std::cos(0.7 * s));
    const Vec3d w(0.2 * std::sin(0.5 * s), 0.3 * s, -0.1 + 0.15 * std::cos(0.8 * s));
    trajectory.push_back({t0 + s, Rigid3d(so3::ExpQuat(w), p)});
  }
  return trajectory;
}

// Each pose perturbed on the left by Gaussian noise: translation sigma_t (m), rotation sigma_r
// (rad per axis).
inline io::Trajectory AddNoise(const io::Trajectory& trajectory, double sigma_t, double sigma_r,
                               unsigned seed) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> normal(0.0, 1.0);
  io::Trajectory noisy = trajectory;
  for (auto& pose : noisy) {
    Vec6d xi;
    for (int k = 0; k < 3; ++k) xi(k) = sigma_t * normal(rng);
    for (int k = 3; k < 6; ++k) xi(k) = sigma_r * normal(rng);
    const Rigid3d delta(so3::ExpQuat(xi.tail<3>()), xi.head<3>());
    pose.T_world_cam = delta * pose.T_world_cam;
  }
  return noisy;
}

// Maps every pose by the similarity (positions as points, rotations composed).
inline io::Trajectory Transform(const io::Trajectory& trajectory, const Sim3d& transform) {
  io::Trajectory out = trajectory;
  for (auto& pose : out) pose.T_world_cam = transform.TransformPose(pose.T_world_cam);
  return out;
}

// A fixed, clearly non-trivial similarity.
inline Sim3d KnownSim3(double scale) {
  return Sim3d(scale, so3::ExpQuat(Vec3d(0.4, -1.1, 2.3)), Vec3d(3.0, -1.5, 0.7));
}

// Largest absolute difference between two similarity matrices.
inline double Sim3Difference(const Sim3d& a, const Sim3d& b) {
  return (a.Matrix() - b.Matrix()).cwiseAbs().maxCoeff();
}

}  // namespace dropd::testing
