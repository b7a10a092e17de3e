#include "dropd/sim/walking_person.h"

#include <algorithm>
#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"

namespace dropd::sim {
namespace {

// Body proportions in metres for a person 1.75 m tall; everything scales with height.
constexpr double kReferenceHeight = 1.75;
constexpr double kUpperLegLength = 0.4225;
constexpr double kLowerLegLength = 0.4225;
constexpr double kHipHalfWidth = 0.09;
constexpr double kTorsoBottom = 0.05;  // above the hip joints
constexpr double kTorsoTop = 0.50;
constexpr double kShoulderHeight = 0.52;  // above the hip joints
constexpr double kShoulderHalfWidth = 0.215;
constexpr double kUpperArmLength = 0.28;
constexpr double kLowerArmLength = 0.30;
constexpr double kArmAbduction = 0.08;  // radians outwards, keeps hands clear of the hips
constexpr double kNeckBottom = 0.59;
constexpr double kNeckTop = 0.65;
constexpr double kHeadBottom = 0.695;
constexpr double kHeadTop = 0.765;
constexpr double kFootBack = 0.03;
constexpr double kFootFront = 0.11;
constexpr double kFootLift = 0.005;  // foot axis above the ankle axis end

struct Radii {
  double x, y;
};
constexpr std::array<Radii, WalkingPerson::kNumLimbs> kRadii = {{
    {0.11, 0.17},    // torso (front-back, lateral)
    {0.05, 0.05},    // neck
    {0.10, 0.085},   // head
    {0.048, 0.048},  // upper arm
    {0.04, 0.04},    // lower arm incl. hand
    {0.075, 0.075},  // upper leg
    {0.055, 0.055},  // lower leg
    {0.045, 0.045},  // foot
}};
constexpr int kCapRings = 3;

// Unit direction of a limb hanging down, swung forward by `angle` and out sideways by `side`.
Vec3d Hanging(double angle, double side) {
  return Vec3d(std::sin(angle), side, -std::cos(angle)).normalized();
}

// Rotation whose z axis is `axis` and whose x axis is as close to `forward` as possible.
Mat3d FrameAlong(const Vec3d& axis, const Vec3d& forward) {
  const Vec3d z = axis.normalized();
  Vec3d x = forward - forward.dot(z) * z;
  if (x.norm() < 1e-9) x = Vec3d::UnitY().cross(z);
  x.normalize();
  Mat3d r;
  r.col(0) = x;
  r.col(1) = z.cross(x);
  r.col(2) = z;
  return r;
}

double LimbLength(WalkingPerson::Limb limb) {
  switch (limb) {
    case WalkingPerson::kTorso:
      return kTorsoTop - kTorsoBottom;
    case WalkingPerson::kNeck:
      return kNeckTop - kNeckBottom;
    case WalkingPerson::kHead:
      return kHeadTop - kHeadBottom;
    case WalkingPerson::kUpperArm:
      return kUpperArmLength;
    case WalkingPerson::kLowerArm:
      return kLowerArmLength;
    case WalkingPerson::kUpperLeg:
      return kUpperLegLength;
    case WalkingPerson::kLowerLeg:
      return kLowerLegLength;
    case WalkingPerson::kFoot:
      return kFootFront + kFootBack;
    case WalkingPerson::kNumLimbs:
      break;
  }
  return 0.0;
}

}  // namespace

void WalkingPerson::Options::Check() const {
  if (!(height > 0.5 && height < 2.5))
    throw ConfigError("sim.person.height", "must be in (0.5, 2.5) m");
  if (!(speed >= 0.0)) throw ConfigError("sim.person.speed", "must be >= 0");
  if (!(stride_length > 0.0)) throw ConfigError("sim.person.stride_length", "must be positive");
  if (!(turn_smoothing >= 0.0)) throw ConfigError("sim.person.turn_smoothing", "must be >= 0");
  if (segments < 3) throw ConfigError("sim.person.segments", "must be at least 3");
}

CapsuleMesh::Shape WalkingPerson::LimbShape(Limb limb, double height, int segments) {
  const double s = height / kReferenceHeight;
  CapsuleMesh::Shape shape;
  shape.radius_x = kRadii[limb].x * s;
  shape.radius_y = kRadii[limb].y * s;
  shape.length = LimbLength(limb) * s;
  shape.segments = segments;
  shape.cap_rings = kCapRings;
  return shape;
}

WalkingPerson::WalkingPerson(std::uint16_t instance_id, WalkPath path, const Options& options,
                             const Materials& materials)
    : instance_id_(instance_id), path_(std::move(path)), options_(options), materials_(materials) {
  options_.Check();
  if (!(materials_.texel_size > 0.0)) {
    throw ConfigError("sim.person.texel_size", "must be positive");
  }
  for (int limb = 0; limb < kNumLimbs; ++limb) {
    meshes_.emplace_back(LimbShape(static_cast<Limb>(limb), options_.height, options_.segments));
  }
}

Rigid3d WalkingPerson::BodyPose(double t) const {
  const double s = options_.start_offset + options_.speed * t;
  const Vec2d p = path_.PointAt(s);
  const Vec2d d = path_.DirectionAt(s, options_.turn_smoothing);
  const double yaw = std::atan2(d.y(), d.x());
  return Rigid3d(Quatd(Eigen::AngleAxisd(yaw, Vec3d::UnitZ())), Vec3d(p.x(), p.y(), 0.0));
}

std::vector<WalkingPerson::Segment> WalkingPerson::Pose(double t) const {
  const double s = options_.height / kReferenceHeight;
  const double walked = options_.speed * t;
  const double phase = 2.0 * std::numbers::pi * walked / options_.stride_length;
  const double ankle = kRadii[kLowerLeg].x * s;
  std::vector<Segment> segments;
  double pelvis = 0.0;
  std::array<std::array<Vec3d, 3>, 2>
      legs;  // hip, knee, ankle per side (pelvis height added later)
  for (int side = 0; side < 2; ++side) {
    const double p = phase + side * std::numbers::pi;
    const double hip = options_.speed > 0.0 ? options_.hip_amplitude * std::sin(p) : 0.0;
    const double knee =
        options_.speed > 0.0 ? options_.knee_amplitude * std::max(0.0, std::cos(p)) : 0.0;
    const double lateral = (side == 0 ? 1.0 : -1.0) * kHipHalfWidth * s;
    legs[side][0] = Vec3d(0.0, lateral, 0.0);
    legs[side][1] = legs[side][0] + kUpperLegLength * s * Hanging(hip, 0.0);
    legs[side][2] = legs[side][1] + kLowerLegLength * s * Hanging(hip - knee, 0.0);
    pelvis = std::max(pelvis, -legs[side][2].z() + ankle);
  }
  const Vec3d up(0.0, 0.0, pelvis);
  for (int side = 0; side < 2; ++side) {
    const Vec3d hip = legs[side][0] + up;
    const Vec3d knee = legs[side][1] + up;
    const Vec3d ankle_point = legs[side][2] + up;
    segments.push_back({kUpperLeg, hip, knee});
    segments.push_back({kLowerLeg, knee, ankle_point});
    const Vec3d foot_base(ankle_point.x(), ankle_point.y(), ankle_point.z() + kFootLift * s);
    segments.push_back({kFoot, foot_base - Vec3d(kFootBack * s, 0.0, 0.0),
                        foot_base + Vec3d(kFootFront * s, 0.0, 0.0)});
    const double p = phase + side * std::numbers::pi;
    const double swing = options_.speed > 0.0 ? -options_.arm_amplitude * std::sin(p) : 0.0;
    const double sign = side == 0 ? 1.0 : -1.0;
    const Vec3d shoulder = up + Vec3d(0.0, sign * kShoulderHalfWidth * s, kShoulderHeight * s);
    const Vec3d elbow = shoulder + kUpperArmLength * s * Hanging(swing, sign * kArmAbduction);
    const Vec3d wrist =
        elbow + kLowerArmLength * s * Hanging(swing + options_.elbow_bend, sign * kArmAbduction);
    segments.push_back({kUpperArm, shoulder, elbow});
    segments.push_back({kLowerArm, elbow, wrist});
  }
  segments.push_back({kTorso, up + Vec3d(0, 0, kTorsoBottom * s), up + Vec3d(0, 0, kTorsoTop * s)});
  segments.push_back({kNeck, up + Vec3d(0, 0, kNeckBottom * s), up + Vec3d(0, 0, kNeckTop * s)});
  segments.push_back({kHead, up + Vec3d(0, 0, kHeadBottom * s), up + Vec3d(0, 0, kHeadTop * s)});
  // Standing, the head top is at pelvis + head top + head cap = options_.height.
  return segments;
}

void WalkingPerson::AppendPolygons(double t, std::vector<SurfacePolygon>* out) const {
  const Rigid3d T_world_body = BodyPose(t);
  for (const Segment& segment : Pose(t)) {
    const Vec3d axis = segment.to - segment.from;
    const Rigid3d T_body_limb(FrameAlong(axis, Vec3d::UnitX()), segment.from);
    meshes_[segment.limb].Append(T_world_body * T_body_limb, materials_.texel_size,
                                 materials_.limb[segment.limb], instance_id_, out);
  }
}

}  // namespace dropd::sim
