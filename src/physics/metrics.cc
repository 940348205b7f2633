// The physics evaluation's metric list from its tallies (see metrics.h).
#include "physics/metrics.h"

#include <algorithm>
#include <cmath>

#include "physics/executive.h"

namespace formica::physics {

Metrics PhysicsMetrics::List(double control_rate_hz, double simulated_s) const {
  auto mean = [](double sum, long n) { return n > 0 ? sum / static_cast<double>(n) : 0.0; };
  auto sd = [](double sum, double sq, long n) {
    if (n < 2) return 0.0;
    const double m = sum / static_cast<double>(n);
    return std::sqrt(std::max(0.0, (sq - static_cast<double>(n) * m * m) / static_cast<double>(n - 1)));
  };
  auto mode_s = [&](PhysicsMode m) {
    return static_cast<double>(mode_periods[static_cast<std::size_t>(m)]) / control_rate_hz;
  };
  return {
      {"pickups", static_cast<double>(pickups)},
      {"pickup_error_mean_m", mean(pickup_err_sum, pickups)},
      {"pickup_error_sd_m", sd(pickup_err_sum, pickup_err_sq, pickups)},
      {"arrivals_informed", static_cast<double>(arrivals)},
      {"arrival_error_mean_m", mean(arrival_err_sum, arrivals)},
      {"arrival_error_sd_m", sd(arrival_err_sum, arrival_err_sq, arrivals)},
      {"site_fidelity_returns", static_cast<double>(returns)},
      {"return_error_sq_sum_m2", return_err_sq},
      {"robot_collisions", static_cast<double>(robot_collisions)},
      {"fence_collisions", static_cast<double>(fence_collisions)},
      {"tag_passes", static_cast<double>(tag_passes)},
      {"tag_detections", static_cast<double>(tag_detections)},
      {"neighbour_counts", static_cast<double>(neighbour_counts)},
      {"neighbours_true", static_cast<double>(neighbours_true)},
      {"neighbours_counted", static_cast<double>(neighbours_counted)},
      {"tag_passes_whole", static_cast<double>(tag_passes_whole)},
      {"tag_detections_whole", static_cast<double>(tag_detections_whole)},
      {"camera_frames", static_cast<double>(frames_rendered)},
      {"camera_frames_gated", static_cast<double>(frames_gated)},
      {"tags_decoded", static_cast<double>(tags_decoded)},
      {"decoded_unusable", static_cast<double>(decoded_unusable)},
      {"approach_failures", static_cast<double>(approach_failures)},
      {"travel_steps", static_cast<double>(travel_steps)},
      {"search_steps", static_cast<double>(search_steps)},
      {"heading_redraws", static_cast<double>(redraws)},
      {"avoid_periods", static_cast<double>(avoid_periods)},
      // Robot-seconds spent in each mode (avoidance happens inside them; see avoid_periods).
      {"robot_s_travelling", mode_s(PhysicsMode::kDeparting)},
      {"robot_s_searching", mode_s(PhysicsMode::kSearchTurn) + mode_s(PhysicsMode::kSearchMove)},
      {"robot_s_returning", mode_s(PhysicsMode::kReturning)},
      {"robot_s_approaching", mode_s(PhysicsMode::kApproaching)},
      {"robot_s_counting", mode_s(PhysicsMode::kCounting)},
      {"simulated_s", simulated_s},
  };
}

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
  }
}

void PhysicsMetrics::AppendProfiles(Metrics& out) const {
  out.push_back({"count_tag_passes", static_cast<double>(count_tag_passes)});
  out.push_back({"count_tag_detections", static_cast<double>(count_tag_detections)});
  localisation.Append("localisation_error", out);
  travel.Append("travel_error", out);
}

}  // namespace formica::physics
