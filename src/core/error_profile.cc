#include "core/error_profile.h"

#include <algorithm>
#include <cmath>

namespace formica {

int ProfileBins(double size_m, const Vec2& nest_W) {
  const double half = 0.5 * size_m;
  double far = 0;
  for (double x : {-half, half}) {
    for (double y : {-half, half}) far = std::max(far, (Vec2(x, y) - nest_W).norm());
  }
  return std::max(1, static_cast<int>(std::ceil(far / kProfileBinM)));
}

void ErrorProfile::Add(double distance_m, const Vec2& error) {
  if (bins.empty()) return;
  // Beyond the last bin (or not finite: a failing evaluation, whose metrics are not pooled): the last.
  const double k = std::floor(distance_m / kProfileBinM);
  const std::size_t last = bins.size() - 1;
  Bin& b = bins[k >= 0 && k < static_cast<double>(last) ? static_cast<std::size_t>(k) : (k < 0 ? 0 : last)];
  ++b.n;
  b.sum_x += error.x();
  b.sum_y += error.y();
  b.sq_x += error.x() * error.x();
  b.sq_y += error.y() * error.y();
  b.sum_d += distance_m;
}

void ErrorProfile::Merge(const ErrorProfile& other) {
  for (std::size_t k = 0; k < bins.size() && k < other.bins.size(); ++k) {
    Bin& b = bins[k];
    const Bin& o = other.bins[k];
    b.n += o.n;
    b.sum_x += o.sum_x;
    b.sum_y += o.sum_y;
    b.sq_x += o.sq_x;
    b.sq_y += o.sq_y;
    b.sum_d += o.sum_d;
  }
}

void ErrorProfile::Append(const std::string& name, Metrics& out) const {
  for (std::size_t k = 0; k < bins.size(); ++k) {
    const std::string bin = name + "_bin" + std::to_string(k);
    const Bin& b = bins[k];
    out.push_back({bin + "_n", static_cast<double>(b.n)});
    out.push_back({bin + "_sum_x_m", b.sum_x});
    out.push_back({bin + "_sum_y_m", b.sum_y});
    out.push_back({bin + "_sq_x_m2", b.sq_x});
    out.push_back({bin + "_sq_y_m2", b.sq_y});
    out.push_back({bin + "_sum_d_m", b.sum_d});
  }
}

}  // namespace formica
