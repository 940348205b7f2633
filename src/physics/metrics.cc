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

void PhysicsMetrics::AddArrival(int robot, const Vec2& at, const Vec2& est, const Vec2& target_W, const Vec2& nest_W,
                                const Vec2* own_site, const FindPlaces::Find* find) {
  const double e = (at - est).norm();
  arrival_err_sum += e;
  arrival_err_sq += e * e;
  ++arrivals;
  // The lab's travel profile: true arrival point against the target driven to, binned by
  // the target's distance from the nest.
  travel.Add((target_W - nest_W).norm(), at - target_W);
  if (own_site) {
    // The whole error of a return to one's own find, as the grid's σ models it (at the
    // recording and again on the way out): where the robot is against where it found.
    return_err_sq += (at - *own_site).squaredNorm();
    ++returns;
  }
  if (find) {
    // Back at a delivered find: the true arrival against the find's true place, the robot's
    // own (a return) or another's (a recruit), by the find's distance.
    (find->robot == robot ? return_error : recruit_error).Add((find->true_W - nest_W).norm(), at - find->true_W);
  }
}

void PhysicsMetrics::AppendProfiles(Metrics& out) const {
  out.push_back({"count_tag_passes", static_cast<double>(count_tag_passes)});
  out.push_back({"count_tag_detections", static_cast<double>(count_tag_detections)});
  localisation.Append("localisation_error", out);
  travel.Append("travel_error", out);
  return_error.Append("return_error", out);
  recruit_error.Append("recruit_error", out);
}

}  // namespace formica::physics
