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

/// The result of a t-test: statistic, degrees of freedom, two-sided p-value.
struct TTest {
  double t = 0.0;
  double dof = 0.0;
  double p = 1.0;
};

/// Two-sample t-test with pooled variance (Student): dof = n1 + n2 - 2. Needs n1, n2 >= 2.
TTest StudentTTest(const std::vector<double>& a, const std::vector<double>& b);
/// Two-sample t-test without assuming equal variances (Welch-Satterthwaite dof).
TTest WelchTTest(const std::vector<double>& a, const std::vector<double>& b);
/// Paired t-test on a[i] - b[i] (same length >= 2).
TTest PairedTTest(const std::vector<double>& a, const std::vector<double>& b);

/// Two-sided Student-t quantile t_{1 - alpha/2, dof} (Boost.Math).
double StudentTQuantile(double alpha, double dof);

}  // namespace formica
