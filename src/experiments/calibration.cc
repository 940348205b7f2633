#include "experiments/calibration.h"

#include <cmath>
#include <limits>
#include <stdexcept>

namespace formica::experiments {

double FindsPerSearchStep(const std::vector<EvaluationResult>& results) {
  double pickups = 0, steps = 0;
  for (const EvaluationResult& r : results) {
    if (!r.ok) continue;
    pickups += r.metric("pickups");
    steps += r.metric("search_steps");
  }
  return steps > 0 ? pickups / steps : std::numeric_limits<double>::quiet_NaN();
}

DetectionFit FitDetectionMissRate(const std::function<WorldSpec(double)>& grid_at, const Genome& genome,
                                  double target, int replicates, std::uint64_t seed, ga::BatchEvaluator& evaluator,
                                  double tolerance) {
  if (!std::isfinite(target) || target < 0) throw std::invalid_argument("FitDetectionMissRate: no finite target");
  if (replicates < 1) throw std::invalid_argument("FitDetectionMissRate: replicates < 1");
  std::vector<ga::EvaluationTask> tasks;
  for (int i = 0; i < replicates; ++i) tasks.push_back({0, SeedsForReplicate(seed, static_cast<std::uint64_t>(i))});
  DetectionFit fit;
  fit.target = target;
  auto finds = [&](double d) {
    const double f = FindsPerSearchStep(evaluator.EvaluateAll(grid_at(d), {genome}, tasks));
    fit.evaluations += replicates;
    if (!std::isfinite(f)) throw std::runtime_error("calibration: the grid's robots made no search step");
    return f;
  };
  constexpr double kMax = 0.999;
  fit.at_zero = finds(0.0);
  if (target >= fit.at_zero) {
    fit.at_bound = true;
    fit.achieved = fit.at_zero;
    return fit;
  }
  const double at_max = finds(kMax);
  if (target <= at_max) {
    fit.at_bound = true;
    fit.miss_rate = kMax;
    fit.achieved = at_max;
    return fit;
  }
  // Finds per step fall as d_e rises; with common seeds the trials are close to
  // monotone, and bisection keeps the target between the ends either way.
  double lo = 0, hi = kMax, f_lo = fit.at_zero, f_hi = at_max;
  while (hi - lo > tolerance) {
    const double mid = 0.5 * (lo + hi);
    const double f = finds(mid);
    if (f > target) {
      lo = mid, f_lo = f;
    } else {
      hi = mid, f_hi = f;
    }
  }
  // The nearer end.
  if (std::fabs(f_lo - target) <= std::fabs(f_hi - target)) {
    fit.miss_rate = lo, fit.achieved = f_lo;
  } else {
    fit.miss_rate = hi, fit.achieved = f_hi;
  }
  return fit;
}

}  // namespace formica::experiments
