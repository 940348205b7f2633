#include "core/stats.h"

#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.h"

namespace formica {

double StudentTQuantile(double alpha, double dof) {
  boost::math::students_t dist(dof);
  return boost::math::quantile(boost::math::complement(dist, alpha / 2));
}

Summary Summarize(const std::vector<double>& values) {
  FORMICA_THROW_UNLESS(!values.empty(), values.size());
  Summary s;
  s.n = static_cast<int>(values.size());
  double sum = 0;
  for (double v : values) sum += v;
  s.mean = sum / s.n;
  if (s.n < 2) {
    s.ci95 = std::numeric_limits<double>::quiet_NaN();
    return s;
  }
  double ss = 0;
  for (double v : values) ss += (v - s.mean) * (v - s.mean);
  s.sd = std::sqrt(ss / (s.n - 1));
  s.ci95 = StudentTQuantile(0.05, s.n - 1) * s.sd / std::sqrt(static_cast<double>(s.n));
  return s;
}

}  // namespace formica
