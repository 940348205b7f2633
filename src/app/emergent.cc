#include "app/emergent.h"

#include <algorithm>
#include <cmath>
#include <string>

#include "core/error_profile.h"

namespace formica::app {

namespace {

bool HasMetric(const EvaluationResult& r, const std::string& name) {
  return r.metrics.Find(name) != nullptr;
}

constexpr double kBinM = kProfileBinM;  // bin k is [k, k + 1) m

// The failures of `results` as a list of reasons.
nlohmann::json Failures(const std::vector<EvaluationResult>& results) {
  nlohmann::json reasons = nlohmann::json::array();
  for (const EvaluationResult& r : results) {
    if (!r.ok) reasons.push_back(r.failure);
  }
  return reasons;
}

// A grid world's emergent errors: only the lab's terms, from its injected errors.
nlohmann::json GridEmergent(const std::vector<EvaluationResult>& results) {
  nlohmann::json e;
  double pickups = 0, misses = 0, nb_true = 0, nb_counted = 0;
  for (const EvaluationResult& r : results) {
    if (!r.ok) continue;
    pickups += r.metric("pickups");
    misses += r.metric("detection_misses");
    nb_true += r.metric("neighbours_true");
    nb_counted += r.metric("neighbours_counted");
  }
  auto share = [](double seen, double of) { return of > 0 ? nlohmann::json(seen / of) : nlohmann::json(nullptr); };
  e["localisation_error"] = PooledProfile(results, "localisation_error");
  e["travel_error"] = PooledProfile(results, "travel_error");
  e["return_error"] = PooledProfile(results, "return_error");
  e["recruit_error"] = PooledProfile(results, "recruit_error");
  // A look at a resource (the search's look-ahead check) finds it with this share.
  e["tag_detection_probability"] = share(pickups, pickups + misses);
  e["neighbour_detection_probability"] = share(nb_counted, nb_true);
  const nlohmann::json reasons = Failures(results);
  e["failed_evaluations"] = reasons.size();
  e["failures"] = reasons;
  return e;
}

}  // namespace

nlohmann::json PooledProfile(const std::vector<EvaluationResult>& results, const std::string& name) {
  nlohmann::json bins = nlohmann::json::array();
  const auto first = std::find_if(results.begin(), results.end(), [](const EvaluationResult& r) { return r.ok; });
  if (first == results.end()) return bins;
  for (int k = 0;; ++k) {
    const std::string bin = name + "_bin" + std::to_string(k);
    if (!HasMetric(*first, bin + "_n")) break;
    double n = 0, sx = 0, sy = 0, qx = 0, qy = 0, sd_sum = 0;
    const bool has_d = HasMetric(*first, bin + "_sum_d_m");
    for (const EvaluationResult& r : results) {
      if (!r.ok) continue;
      n += r.metric(bin + "_n");
      sx += r.metric(bin + "_sum_x_m");
      sy += r.metric(bin + "_sum_y_m");
      qx += r.metric(bin + "_sq_x_m2");
      qy += r.metric(bin + "_sq_y_m2");
      if (has_d) sd_sum += r.metric(bin + "_sum_d_m");
    }
    auto mean = [&](double s) { return n > 0 ? nlohmann::json(s / n) : nlohmann::json(nullptr); };
    auto sd = [&](double s, double q) {
      if (n < 2) return nlohmann::json(nullptr);
      const double m = s / n;
      return nlohmann::json(std::sqrt(std::max(0.0, (q - n * m * m) / (n - 1))));
    };
    nlohmann::json b;
    b["from_m"] = kBinM * k;
    b["to_m"] = kBinM * (k + 1);
    b["n"] = n;
    b["mean_d_m"] = has_d ? mean(sd_sum) : nlohmann::json(nullptr);  // the events' mean distance
    b["mean_x_m"] = mean(sx);
    b["mean_y_m"] = mean(sy);
    b["sd_x_m"] = sd(sx, qx);
    b["sd_y_m"] = sd(sy, qy);
    // The root mean square of the error's length (for the return and recruit errors: how far
    // from the find the robot arrives).
    b["rms_m"] = n > 0 ? nlohmann::json(std::sqrt((qx + qy) / n)) : nlohmann::json(nullptr);
    bins.push_back(b);
  }
  return bins;
}

bool IsPhysicsResult(const EvaluationResult& r) {
  return r.metrics.Find("pickup_error_mean_m") != nullptr;
}

bool HasEmergent(const EvaluationResult& r) { return IsPhysicsResult(r) || HasMetric(r, "localisation_error_bin0_n"); }

nlohmann::json EmergentErrors(const std::vector<EvaluationResult>& results) {
  const auto first = std::find_if(results.begin(), results.end(), [](const EvaluationResult& r) { return r.ok; });
  if (first != results.end() && !IsPhysicsResult(*first)) return GridEmergent(results);
  nlohmann::json emergent;
  // Each evaluation reports the mean and sd of its own n events, so the pooled figures are exact.
  auto pooled = [&](const std::string& key, const std::string& count) {
    double n_all = 0, sum = 0, sq = 0;
    for (const EvaluationResult& r : results) {
      if (!r.ok) continue;
      const double nk = r.metric(count), mk = r.metric(key + "_error_mean_m"), sk = r.metric(key + "_error_sd_m");
      n_all += nk;
      sum += nk * mk;
      sq += (nk > 1 ? (nk - 1) * sk * sk : 0.0) + nk * mk * mk;
    }
    nlohmann::json e;
    e["n"] = n_all;
    const double mean = n_all > 0 ? sum / n_all : 0.0;
    e["mean_m"] = n_all > 0 ? nlohmann::json(mean) : nlohmann::json(nullptr);
    e["sd_m"] = n_all > 1 ? nlohmann::json(std::sqrt(std::max(0.0, (sq - n_all * mean * mean) / (n_all - 1))))
                          : nlohmann::json(nullptr);
    emergent[key + "_error"] = e;
  };
  pooled("pickup", "pickups");
  pooled("arrival", "arrivals_informed");
  double ok_n = 0, robot = 0, fence = 0, passes = 0, detections = 0, whole = 0, whole_detected = 0, nb_true = 0,
         nb_counted = 0, frames = 0, gated = 0;
  const nlohmann::json reasons = Failures(results);
  for (const EvaluationResult& r : results) {
    if (!r.ok) continue;
    ++ok_n;
    robot += r.metric("robot_collisions");
    fence += r.metric("fence_collisions");
    passes += r.metric("tag_passes");
    detections += r.metric("tag_detections");
    whole += r.metric("tag_passes_whole");
    whole_detected += r.metric("tag_detections_whole");
    nb_true += r.metric("neighbours_true");
    nb_counted += r.metric("neighbours_counted");
    frames += r.metric("camera_frames");
    gated += r.metric("camera_frames_gated");
  }
  auto rate = [](double seen, double of) { return of > 0 ? nlohmann::json(1 - seen / of) : nlohmann::json(nullptr); };
  double returns = 0, return_sq = 0;
  for (const EvaluationResult& r : results) {
    if (!r.ok) continue;
    returns += r.metric("site_fidelity_returns");
    return_sq += r.metric("return_error_sq_sum_m2");
  }
  // Returns to one's own find: RMS distance between arrival and the find's true place.
  nlohmann::json ret;
  ret["n"] = returns;
  ret["rms_m"] = returns > 0 ? nlohmann::json(std::sqrt(return_sq / returns)) : nlohmann::json(nullptr);
  emergent["site_fidelity_return_error"] = ret;
  emergent["tag_passes"] = passes;
  emergent["detection_miss_rate"] = rate(detections, passes);
  emergent["neighbour_count_miss_rate"] = rate(nb_counted, nb_true);
  if (frames + gated > 0) {
    // Camera detector: passes in which the tag's black square lay wholly in the image at
    // least once, and the decoder's own miss rate among them (the rest of the detection
    // miss rate is geometry: tags that only grazed the view).
    emergent["tag_passes_whole"] = whole;
    emergent["decoder_miss_rate"] = rate(whole_detected, whole);
    emergent["camera_frames_per_evaluation"] = ok_n > 0 ? frames / ok_n : 0.0;
    emergent["camera_frames_gated_share"] = gated / (frames + gated);
  }
  emergent["robot_collisions_per_evaluation"] = ok_n > 0 ? robot / ok_n : 0.0;
  emergent["fence_collisions_per_evaluation"] = ok_n > 0 ? fence / ok_n : 0.0;
  // The lab's terms (docs/iant-world.md): error profiles and detection probabilities.
  // Tag detection counts the passes of searches (those of neighbour counts are apart).
  emergent["localisation_error"] = PooledProfile(results, "localisation_error");
  emergent["travel_error"] = PooledProfile(results, "travel_error");
  // Back at a delivered find: one's own (site fidelity) and another robot's (recruited).
  emergent["return_error"] = PooledProfile(results, "return_error");
  emergent["recruit_error"] = PooledProfile(results, "recruit_error");
  double count_passes = 0, count_detections = 0;
  for (const EvaluationResult& r : results) {
    if (!r.ok || !HasMetric(r, "count_tag_passes")) continue;
    count_passes += r.metric("count_tag_passes");
    count_detections += r.metric("count_tag_detections");
  }
  auto share = [](double seen, double of) { return of > 0 ? nlohmann::json(seen / of) : nlohmann::json(nullptr); };
  emergent["tag_detection_probability"] = share(detections - count_detections, passes - count_passes);
  emergent["neighbour_detection_probability"] = share(nb_counted, nb_true);
  emergent["failed_evaluations"] = reasons.size();
  emergent["failures"] = reasons;
  return emergent;
}

}  // namespace formica::app
