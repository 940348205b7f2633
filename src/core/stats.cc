#include "core/stats.h"

#include <cmath>
#include <limits>

#include <boost/math/distributions/students_t.hpp>

#include "core/error.h"

namespace formica {

namespace {
// Two-sided p-value of t with `dof` degrees of freedom (Boost.Math); a zero
// spread gives t = ±inf (p = 0) or, with equal means, t = 0 (p = 1).
double TwoSidedP(double t, double dof) {
  if (std::isnan(t)) return 1.0;
  if (std::isinf(t)) return 0.0;
  boost::math::students_t dist(dof);
  return 2 * boost::math::cdf(boost::math::complement(dist, std::fabs(t)));
}
double Ratio(double num, double den) {
  if (den > 0) return num / den;
  return num == 0 ? 0.0 : std::copysign(std::numeric_limits<double>::infinity(), num);
}
}  // namespace

TTest StudentTTest(const std::vector<double>& a, const std::vector<double>& b) {
  FORMICA_THROW_UNLESS(a.size() >= 2 && b.size() >= 2, a.size(), b.size());
  const Summary sa = Summarize(a), sb = Summarize(b);
  const double n1 = sa.n, n2 = sb.n;
  const double pooled = ((n1 - 1) * sa.sd * sa.sd + (n2 - 1) * sb.sd * sb.sd) / (n1 + n2 - 2);
  TTest r;
  r.dof = n1 + n2 - 2;
  r.t = Ratio(sa.mean - sb.mean, std::sqrt(pooled * (1 / n1 + 1 / n2)));
  r.p = TwoSidedP(r.t, r.dof);
  return r;
}

TTest WelchTTest(const std::vector<double>& a, const std::vector<double>& b) {
  FORMICA_THROW_UNLESS(a.size() >= 2 && b.size() >= 2, a.size(), b.size());
  const Summary sa = Summarize(a), sb = Summarize(b);
  const double va = sa.sd * sa.sd / sa.n, vb = sb.sd * sb.sd / sb.n;
  TTest r;
  r.t = Ratio(sa.mean - sb.mean, std::sqrt(va + vb));
  const double den = va * va / (sa.n - 1) + vb * vb / (sb.n - 1);
  r.dof = den > 0 ? (va + vb) * (va + vb) / den : sa.n + sb.n - 2.0;
  r.p = TwoSidedP(r.t, r.dof);
  return r;
}

TTest PairedTTest(const std::vector<double>& a, const std::vector<double>& b) {
  FORMICA_THROW_UNLESS(a.size() == b.size() && a.size() >= 2, a.size(), b.size());
  std::vector<double> d(a.size());
  for (std::size_t i = 0; i < a.size(); ++i) d[i] = a[i] - b[i];
  const Summary s = Summarize(d);
  TTest r;
  r.dof = s.n - 1;
  r.t = Ratio(s.mean, s.sd / std::sqrt(static_cast<double>(s.n)));
  r.p = TwoSidedP(r.t, r.dof);
  return r;
}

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
