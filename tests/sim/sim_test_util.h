#pragma once

// Shared helpers of the simulator tests: small scenarios and the ground-truth consistency checks
// (reprojecting a frame's exact depth into another frame with the true poses).

#include <opencv2/core.hpp>

#include <string>

#include "dropd/core/pinhole_camera.h"
#include "dropd/core/rigid3d.h"
#include "dropd/sim/rendered_frame.h"
#include "dropd/sim/scenario.h"
#include "dropd/sim/surface_polygon.h"

namespace dropd::sim::testing {

// A scenario at test resolution, image noise off unless asked for.
Scenario SmallScenario(const std::string& name, int width = 160, int height = 120, int frames = 30,
                       bool noise = false, std::uint64_t seed = 3);

RenderedFrame RenderFrame(Scenario* scenario, int index);

int CountPersonPixels(const RenderedFrame& frame);
// Among frames 0, step, 2 step, ... < scenario->num_frames, the one showing the most person pixels.
int FrameWithMostPeople(Scenario* scenario, int step);

struct ReprojectionStats {
  int candidates = 0;   // reprojected into the other image onto a smooth, unoccluded surface
  int depth_agree = 0;  // |z_predicted - z_observed| <= depth tolerance
  double median_gray_diff = 0.0;  // over agreeing pixels, 8-bit grey levels
  double p90_gray_diff = 0.0;
  double agree_fraction() const { return candidates > 0 ? double(depth_agree) / candidates : 0.0; }
};

using IdFilter = bool (*)(std::uint16_t id);

// Reprojects the pixels of frame a whose instance id passes `use_a` into frame b. A pixel is a
// candidate if it lands inside b where the 2x2 neighbourhood of b passes `use_b` and lies on one
// plane (no bilinear cross term in its inverse depth), and it is not hidden behind b's surface by
// more than `occlusion_margin` metres. Depth is compared through bilinearly interpolated inverse
// depth (exact on planes).
ReprojectionStats Reproject(const PinholeCamera& camera, const RenderedFrame& a,
                            const Rigid3d& T_world_a, const RenderedFrame& b,
                            const Rigid3d& T_world_b, IdFilter use_a, IdFilter use_b,
                            double depth_tolerance, double occlusion_margin = 0.01);

// Euclidean distance from a point to a convex planar polygon (its interior included).
double DistanceToPolygon(const Vec3d& point, const SurfacePolygon& polygon);

bool IsPersonId(std::uint16_t id);  // people have ids below kFirstFurnitureInstance, > 0
bool IsStaticId(std::uint16_t id);
bool AnyId(std::uint16_t id);

}  // namespace dropd::sim::testing
