#include "dropd/sim/moving_object.h"

#include <cmath>
#include <numbers>

#include "dropd/core/errors.h"

namespace dropd::sim {

void MovingObject::Motion::Check() const {
  if (!(period > 0.0) || !std::isfinite(period)) {
    throw ConfigError("sim.movers.period", "must be positive and finite");
  }
  if (!origin_from.allFinite() || !origin_to.allFinite() || !std::isfinite(yaw_from) ||
      !std::isfinite(yaw_swing) || !std::isfinite(phase)) {
    throw ConfigError("sim.movers", "motion parameters must be finite");
  }
}

MovingObject::MovingObject(std::uint16_t instance_id, std::vector<SurfacePolygon> body_polygons,
                           const Motion& motion)
    : instance_id_(instance_id), body_(std::move(body_polygons)), motion_(motion) {
  motion_.Check();
  if (instance_id_ == 0) throw ConfigError("sim.movers", "instance id 0 is the background");
  for (SurfacePolygon& p : body_) p.instance_id = instance_id_;
}

Rigid3d MovingObject::BodyPose(double t) const {
  const double s =
      0.5 * (1.0 - std::cos(2.0 * std::numbers::pi * (t / motion_.period + motion_.phase)));
  const Vec3d origin = motion_.origin_from + s * (motion_.origin_to - motion_.origin_from);
  const double yaw = motion_.yaw_from + s * motion_.yaw_swing;
  return Rigid3d(Quatd(Eigen::AngleAxisd(yaw, Vec3d::UnitZ())), origin);
}

void MovingObject::AppendPolygons(double t, std::vector<SurfacePolygon>* out) const {
  const Rigid3d T_world_body = BodyPose(t);
  const Mat3d R = T_world_body.rotation().toRotationMatrix();
  for (SurfacePolygon p : body_) {
    for (int i = 0; i < p.num_vertices; ++i) p.vertices[i] = T_world_body * p.vertices[i];
    p.normal = R * p.normal;
    out->push_back(p);
  }
}

}  // namespace dropd::sim
