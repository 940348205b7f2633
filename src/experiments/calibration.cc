#include "experiments/calibration.h"

#include <cmath>
#include <limits>
#include <sstream>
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

DistanceFit FitDistanceError(const std::vector<ProfileBin>& bins, double cell_m, double fence_m,
                             const std::string& name, double min_events) {
  DistanceFit fit;
  fit.model.on = true;
  const double rounding = cell_m * cell_m / 12;
  for (int a = 0; a < 2; ++a) {
    // The bins that take part (their measured sd alone decides).
    std::vector<const ProfileBin*> use;
    std::ostringstream used;
    for (const ProfileBin& b : bins) {
      const double sd = b.sd_m[a];
      if (!(b.n >= min_events) || !std::isfinite(sd)) continue;
      if (std::sqrt(std::max(sd * sd - rounding, 0.0)) < cell_m || b.to_m + 2 * sd > fence_m) continue;
      use.push_back(&b);
      fit.events_used[a] += b.n;
      used << (use.size() > 1 ? ", " : "") << b.from_m << "-" << b.to_m;
    }
    fit.bins_used[a] = static_cast<int>(use.size());
    if (use.size() < 2) {
      throw std::runtime_error(name + ": " + std::to_string(use.size()) + " bin(s) on the " + (a ? "y" : "x") +
                               " axis hold " + std::to_string(static_cast<long>(min_events)) +
                               " events or more with an sd of a cell or more, within the fence (two are needed): "
                               "measure more evaluations");
    }
    // A bin's variance is the line's at its mean distance, plus slope² times the spread of
    // its events' distances (taken as uniform over the bin: width² / 12), plus the rounding.
    // The slope is not known before the fit: five rounds, each correcting by the last.
    double slope = 0, intercept = 0;
    for (int round = 0; round < 5; ++round) {
      double w_sum = 0, wd = 0, wy = 0, wdd = 0, wdy = 0;
      for (const ProfileBin* b : use) {
        const double width = b->to_m - b->from_m;
        const double sd = b->sd_m[a];
        const double y = std::sqrt(std::max(sd * sd - rounding - slope * slope * width * width / 12, 0.0));
        const double d = std::isfinite(b->mean_d_m) ? b->mean_d_m : 0.5 * (b->from_m + b->to_m);
        const double w = b->n / std::max(y * y, rounding);
        w_sum += w, wd += w * d, wy += w * y, wdd += w * d * d, wdy += w * d * y;
      }
      const double d_mean = wd / w_sum, y_mean = wy / w_sum;
      const double sdd = wdd - w_sum * d_mean * d_mean, sdy = wdy - w_sum * d_mean * y_mean;
      slope = sdd > 0 ? std::max(sdy / sdd, 0.0) : 0.0;  // the model's slope is >= 0: a falling line is fitted flat
      intercept = y_mean - slope * d_mean;
    }
    fit.model.slope[a] = slope;
    fit.model.intercept_m[a] = intercept;
    fit.bins_text[a] = used.str() + " m";
  }
  return fit;
}

}  // namespace formica::experiments
