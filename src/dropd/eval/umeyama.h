#pragma once

// Closed-form least-squares alignment of two corresponding point sets (Horn 1987 / Umeyama 1991):
// the similarity S (or rigid transform, scale fixed to 1) minimising sum_i |target_i - S
// source_i|^2. The SVD solution with the determinant correction always returns a proper rotation,
// also when the best orthogonal fit would be a reflection. It is the same estimator as evo's
// umeyama_alignment and, without scale, as evaluate_ate.py's align().

#include <vector>

#include "dropd/core/sim3d.h"
#include "dropd/core/types.h"

namespace dropd::eval {

struct UmeyamaOptions {
  bool with_scale = false;
  // The point sets are degenerate (the rotation is not unique: all points coincide or lie on one
  // line) when the second singular value of their cross-covariance is below this fraction of the
  // first. Numerical noise on exactly collinear points is ~1e-16.
  double degenerate_ratio = 1e-12;
  void Check() const;  // ConfigError "umeyama.degenerate_ratio"
};

// S with target ~= S * source (scale 1 unless options.with_scale). InputError for fewer than 3
// points, different sizes, non-finite coordinates or degenerate (coincident / collinear) input.
Sim3d Umeyama(const std::vector<Vec3d>& source, const std::vector<Vec3d>& target,
              const UmeyamaOptions& options = {});

}  // namespace dropd::eval
