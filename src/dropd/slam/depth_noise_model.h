#pragma once

// Standard deviation sigma_d of a depth measurement, the weight of the depth prior in tracking and
// bundle adjustment, and how that prior enters the optimisation. Structured-light sensors have
// noise growing with the square of depth (Khoshelham & Elberink 2012: ~1.4 mm at 1 m); a monocular
// network's error is roughly relative, a few percent of depth, much larger than a sensor's, and,
// worse, wrong in shape: a poster gets the depth of what it shows, planes bend, far range
// compresses. Such errors are not noise: they repeat in every frame that sees the same surface.
// The model therefore (1) keeps the prior separate from the keypoint's reprojection under a
// heavy-tailed kernel, so a wrong depth loses its weight without taking the keypoint's track with
// it, and (2) treats the priors of one map point from several keyframes as correlated, so that
// however many keyframes see a point the network counts about once while the multi-view evidence
// keeps growing. RGB-D ORB-SLAM3's weighting (virtual stereo coordinate) is a selectable mode, so
// the "unmodified ORB-SLAM3 back end" the paper builds on stays comparable.

#include <string>

namespace dropd::slam {

// How sigma_d grows with depth.
enum class DepthWeighting {
  kRelative,  // sensor: quadratic; predicted: proportional to depth (the options below)
  kOrbSlam3,  // sigma_d = sigma_px(level) d^2 / bf; no prior beyond orbslam_th_depth
};

// How a depth prior enters optimisation.
enum class DepthPriorLoss {
  kJointHuber,   // one Huber kernel on the 3-DOF (u, v, d) error; an observation failing the
                 // 3-DOF chi-square test is dropped whole (ORB-SLAM3's stereo edge)
  kSplitCauchy,  // the prior is its own residual under a Cauchy kernel; a prior failing the 1-DOF
                 // test is dropped, the keypoint's reprojection stays
};

DepthWeighting ParseDepthWeighting(const std::string& name);
std::string DepthWeightingName(DepthWeighting weighting);
DepthPriorLoss ParseDepthPriorLoss(const std::string& name);
std::string DepthPriorLossName(DepthPriorLoss loss);

struct DepthNoiseOptions {
  // Sensor: sigma = max(sensor_min_sigma, sensor_quadratic * d^2)  [m].
  double sensor_quadratic = 0.0025;
  double sensor_min_sigma = 0.003;
  // Predicted: sigma = max(predicted_min_sigma, predicted_relative * d)  [m]. A network errs in
  // smooth, frame-correlated patterns that repeat on a surface; priors tighter than its real error
  // hold the map in its distorted shape and keep bundle adjustment (and loop correction) from
  // straightening it, priors wider than it throw information away. So by default the width is
  // the depth model's own declared error (DepthEstimator::RelativeSigma: FastDepth 0.3, measured
  // 0.17-0.30 after scale alignment on the photo suite's renders), and predicted_relative is the
  // fallback for models that declare none, set for Depth Anything V2-class networks (AbsRel 0.09
  // after scaling): on loop_room (simulated DAv2) 0.05 gave ATE 7.7 / 6.1 cm without / with loop
  // closing, 0.12 gives 5.8 / 1.9 cm; 0.3 there broke walking_people at 320x240 (3.5 -> 11.9 mm).
  // With FastDepth, 0.12 left the hovering photo_room and photo_low_parallax at 3.3x / 3.1x their
  // exact-depth ATE, 0.3 at 1.6x / 2.1x, at the cost of photo_corridor (2.1x -> 3.2x)
  // (docs/results.md, "Priors as wide as the network's error"). The online reliability estimate
  // (depth_reliability_estimator.h) widens this per frame and image region. Setting
  // predicted_relative in a config overrides the model's value.
  double predicted_relative = 0.12;
  bool predicted_relative_from_model = true;
  double predicted_min_sigma = 0.02;

  DepthWeighting weighting = DepthWeighting::kRelative;
  // ORB-SLAM3 mode: Camera.bf (baseline x fx, pixel metres) of its TUM1.yaml, and the close/far
  // split in metres (its ThDepth 40 in baselines: 40 x bf / fx = 40 x 40 / 517.3 = 3.09 m).
  double orbslam_bf = 40.0;
  double orbslam_th_depth = 3.09;

  DepthPriorLoss loss = DepthPriorLoss::kSplitCauchy;
  // Split loss: the Cauchy kernel's scale in sigmas (errors beyond it are discounted, a 5-sigma
  // error weighs 1/26 of a small one), and the 1-DOF chi-square bound (95 %) past which a prior is
  // dropped after the first solve.
  double cauchy_scale = 1.0;
  double chi2_1d = 3.841;
  // Correlation of the depth error at one map point across the keyframes observing it. n priors
  // with equicorrelated errors carry the information of n / (1 + (n - 1) rho) independent ones, so
  // each is weighted by 1 / (1 + (n - 1) rho). A network repeats its mistake on a surface (rho near
  // 1); a sensor's noise is nearly independent between frames.
  double predicted_correlation = 0.8;
  double sensor_correlation = 0.0;
  // Multi-view evidence: a point whose observing keyframes triangulate it with depth sigma
  // sigma_tri (from their widest parallax) has each prior's information scaled by
  // 1 / (1 + gain (sigma_d / sigma_tri)^2), so the network only decides depths the geometry cannot.
  // A consistent shape error (a poster 30 % too near) otherwise holds the map in the network's
  // shape: Cauchy kernels do not help there, as the map starts where the priors are. 0 = off. On
  // the structured-depth test world (StructuredDepthTest) gain 0 / 1 / 3 / 10 / 30 gave keyframe
  // ATE 59 / 16 / 12 / 5.5 / 4.3 mm, frame ATE 60 / 23 / 21 / 19 / 19 mm (with relative 0.12). With
  // the wider priors, 100 (vs 10) halves the hovering sequences' error (docs/results.md).
  double predicted_evidence_gain = 100.0;
  double sensor_evidence_gain = 0.0;
  // Tracking: a map point placed by one keyframe's network depth is uncertain along that
  // keyframe's ray (sigma_d, less once other keyframes triangulate it); that uncertainty, projected
  // into the tracked frame, is added to the match's pixel variance, so frames far from a point's
  // keyframe lean on triangulated points rather than on the network's guesses. Off by default: on
  // the photo suite it is mixed (corridor 2.3 -> 4.8 mm sim3, desk 0.8 -> 0.6, room 2.3 -> 2.5;
  // docs/results.md), though on StructuredDepthTest it now helps frames and keyframes alike.
  bool point_uncertainty_in_tracking = false;

  void Check() const;
};

class DepthNoiseModel {
 public:
  explicit DepthNoiseModel(const DepthNoiseOptions& options) : options_(options) {}

  // sigma_d at `depth`; `pixel_sigma` is the keypoint's localisation sigma (its pyramid level),
  // used by the ORB-SLAM3 weighting only.
  double Sigma(double depth, bool is_sensor, double pixel_sigma = 1.0) const;
  double InvSigma(double depth, bool is_sensor, double pixel_sigma = 1.0) const {
    return 1.0 / Sigma(depth, is_sensor, pixel_sigma);
  }
  // False where the weighting gives no prior at all (ORB-SLAM3's far points).
  bool HasPrior(double depth) const;
  // Factor on the information (1 / sigma^2) of each of `n` priors on one map point.
  double CorrelationWeight(int n, bool is_sensor) const;
  // Factor on a prior's information given the depth sigma that triangulation achieves.
  double EvidenceWeight(double sigma_prior, double sigma_triangulated, bool is_sensor) const;
  bool split() const { return options_.loss == DepthPriorLoss::kSplitCauchy; }
  const DepthNoiseOptions& options() const { return options_; }

 private:
  DepthNoiseOptions options_;
};

}  // namespace dropd::slam
