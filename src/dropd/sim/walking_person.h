#pragma once

// A human-sized articulated figure (torso, neck, head, upper/lower arms and legs, feet as capsules)
// that walks along a closed WalkPath with a simple walking gait: legs swing in antiphase with knees
// flexing during the swing, arms swing opposite to the legs, and the pelvis height follows the
// longer leg so the stance foot stays on the floor. Each person carries one instance id (COCO class
// person in the scene's instance table) on all of its polygons.

#include <array>
#include <cstdint>
#include <vector>

#include "dropd/core/rigid3d.h"
#include "dropd/sim/capsule_mesh.h"
#include "dropd/sim/surface_polygon.h"
#include "dropd/sim/walk_path.h"

namespace dropd::sim {

class WalkingPerson {
 public:
  enum Limb { kTorso, kNeck, kHead, kUpperArm, kLowerArm, kUpperLeg, kLowerLeg, kFoot, kNumLimbs };

  struct Options {
    double height = 1.75;          // metres, floor to top of the head
    double speed = 1.0;            // metres per second along the path; 0 = standing still
    double start_offset = 0.0;     // arc length along the path at t = 0
    double stride_length = 1.3;    // metres walked per gait cycle (two steps)
    double hip_amplitude = 0.42;   // radians of thigh swing
    double knee_amplitude = 0.75;  // radians of knee flexion during the swing phase
    double arm_amplitude = 0.35;   // radians of arm swing
    double elbow_bend = 0.35;      // radians, constant forearm flexion
    double turn_smoothing = 0.3;   // metres of path over which the heading is averaged
    int segments = 12;             // tessellation around each limb

    void Check() const;
  };

  // One texture per limb type (both sides share it) and the metres-per-texel of those textures.
  struct Materials {
    std::array<int, kNumLimbs> limb{};
    double texel_size = 0.005;
  };

  WalkingPerson(std::uint16_t instance_id, WalkPath path, const Options& options,
                const Materials& materials);

  // Shape of a limb for a person of the given height (for sizing textures before construction).
  static CapsuleMesh::Shape LimbShape(Limb limb, double height, int segments);

  // T_world_body: origin on the floor between the feet, x forward, y left, z up.
  Rigid3d BodyPose(double t) const;
  void AppendPolygons(double t, std::vector<SurfacePolygon>* out) const;

  std::uint16_t instance_id() const { return instance_id_; }
  const Options& options() const { return options_; }
  const WalkPath& path() const { return path_; }
  const Materials& materials() const { return materials_; }

 private:
  struct Segment {
    Limb limb;
    Vec3d from;  // body frame
    Vec3d to;
  };
  std::vector<Segment> Pose(double t) const;

  std::uint16_t instance_id_;
  WalkPath path_;
  Options options_;
  Materials materials_;
  std::vector<CapsuleMesh> meshes_;  // indexed by Limb
};

}  // namespace dropd::sim
