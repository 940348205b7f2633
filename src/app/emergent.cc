#include "app/emergent.h"

#include <algorithm>
#include <cmath>
#include <string>

namespace formica::app {

bool IsPhysicsResult(const EvaluationResult& r) {
  return std::any_of(r.metrics.begin(), r.metrics.end(), [](const Metric& m) { return m.name == "pickup_error_mean_m"; });
}

nlohmann::json EmergentErrors(const std::vector<EvaluationResult>& results) {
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
  nlohmann::json reasons = nlohmann::json::array();
  for (const EvaluationResult& r : results) {
    if (!r.ok) {
      reasons.push_back(r.failure);
      continue;
    }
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
  emergent["failed_evaluations"] = reasons.size();
  emergent["failures"] = reasons;
  return emergent;
}

}  // namespace formica::app
