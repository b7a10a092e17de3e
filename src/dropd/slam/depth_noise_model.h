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
  // Predicted: sigma = max(predicted_min_sigma, predicted_relative * d)  [m].
  double predicted_relative = 0.05;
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
