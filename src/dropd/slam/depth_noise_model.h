#pragma once

// Standard deviation sigma_d of a depth measurement, the weight of the depth prior in tracking and
// bundle adjustment. Structured-light sensors have noise growing with the square of depth
// (Khoshelham & Elberink 2012: ~1.4 mm at 1 m); a monocular network's error is roughly relative, a
// few percent of depth, and much larger than a sensor's. Both are floored, so near points do not
// get unbounded weight.

namespace dropd::slam {

struct DepthNoiseOptions {
  // Sensor: sigma = max(sensor_min_sigma, sensor_quadratic * d^2)  [m].
  double sensor_quadratic = 0.0025;
  double sensor_min_sigma = 0.003;
  // Predicted: sigma = max(predicted_min_sigma, predicted_relative * d)  [m]. Networks err by 10 %
  // and more, in smooth, frame-correlated patterns; priors tighter than that hold the map in the
  // network's distorted shape and keep bundle adjustment (and loop correction) from straightening
  // it: on loop_room (simulated DAv2) 0.05 gave ATE 7.7 / 6.1 cm without / with loop closing,
  // 0.12 gives 5.8 / 1.9 cm (docs/results.md).
  double predicted_relative = 0.12;
  double predicted_min_sigma = 0.02;

  void Check() const;
};

class DepthNoiseModel {
 public:
  explicit DepthNoiseModel(const DepthNoiseOptions& options) : options_(options) {}

  double Sigma(double depth, bool is_sensor) const;
  double InvSigma(double depth, bool is_sensor) const { return 1.0 / Sigma(depth, is_sensor); }

 private:
  DepthNoiseOptions options_;
};

}  // namespace dropd::slam
