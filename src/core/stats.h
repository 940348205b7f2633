#pragma once
/// @file
/// Summary statistics of a sample.

#include <vector>

namespace formica {

/// Mean, sample standard deviation and 95% confidence half-width of a sample.
struct Summary {
  int n = 0;
  double mean = 0.0;
  double sd = 0.0;    ///< sample standard deviation (n - 1); 0 for n < 2
  double ci95 = 0.0;  ///< half-width of the 95% Student-t interval of the mean; NaN for n < 2
};

/// Summarises the values (n >= 1).
Summary Summarize(const std::vector<double>& values);

/// Two-sided Student-t quantile t_{1 - alpha/2, dof} (Boost.Math).
double StudentTQuantile(double alpha, double dof);

}  // namespace formica
