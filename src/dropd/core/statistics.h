#pragma once

// Summary statistics used by evaluation, benchmarks and run reports. All functions take values by
// copy where they need to sort, and return NaN for empty input rather than throwing, so reports can
// print "nan" for modules that never ran.

#include <vector>

namespace dropd::stats {

double Mean(const std::vector<double>& values);
// Population standard deviation (divides by N), as evaluate_ate.py and evo report it.
double StdDev(const std::vector<double>& values);
double Rmse(const std::vector<double>& values);
double Median(std::vector<double> values);
// Linear-interpolated percentile, p in [0, 100] (numpy's default method).
double Percentile(std::vector<double> values, double p);
double Min(const std::vector<double>& values);
double Max(const std::vector<double>& values);
// Coefficient of variation sigma / mu (population sigma).
double CoefficientOfVariation(const std::vector<double>& values);

}  // namespace dropd::stats
