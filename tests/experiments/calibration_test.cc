// The per-step detection fit of `formica calibrate`: where the truth is known (a grid
// world with a known d_e stands in for the measured world), the fit gives it back.
#include <cmath>
#include <string>

#include <gtest/gtest.h>

#include "app/builtins.h"
#include "core/config.h"
#include "core/params.h"
#include "core/world_spec.h"
#include "experiments/calibration.h"
#include "ga/evaluator.h"

namespace formica::experiments {
namespace {

const std::string kGrid = std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-grid.yaml";

struct Fixture {
  Registry registry = BuiltinRegistry();
  WorldSpec At(double d) const {
    return LoadWorldFile(kGrid, {ConfigOverride::Parse("errors.detection_miss_rate=" + FormatDouble(d))}, registry);
  }
  Genome genome = LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml",
                                 At(0).controller->parameters(), At(0).controller_id);
  double Finds(double d, std::uint64_t seed, int n, ga::BatchEvaluator& e) const {
    std::vector<ga::EvaluationTask> tasks;
    for (int i = 0; i < n; ++i) tasks.push_back({0, SeedsForReplicate(seed, static_cast<std::uint64_t>(i))});
    return FindsPerSearchStep(e.EvaluateAll(At(d), {genome}, tasks));
  }
};

TEST(Calibration, FindsPerSearchStepPoolsCompletedEvaluations) {
  auto result = [](bool ok, double pickups, double steps) {
    EvaluationResult r;
    r.ok = ok;
    r.metrics = {{"pickups", pickups}, {"search_steps", steps}};
    return r;
  };
  EXPECT_DOUBLE_EQ(FindsPerSearchStep({result(true, 3, 100), result(true, 1, 300), result(false, 50, 50)}), 0.01);
  EXPECT_TRUE(std::isnan(FindsPerSearchStep({result(false, 3, 100)})));
}

TEST(Calibration, PerStepFitRecoversAKnownGridMissRate) {
  // The "measured" finds per step come from 200 grid evaluations at the true d_e on
  // seeds the fit never sees. Between sets of 200 seeds that pooled rate varies by
  // about 0.6% (measured at d_e = 0.3: 0.02026, 0.02051, 0.02032), and it falls by about
  // 0.015 per unit of d_e (0.0238 at 0, 0.0150 at 0.6: slower than 1 - d_e, as a missed
  // resource stays to be found later), so the fitted d_e has an sd of about
  // sqrt(2) * 0.00013 / 0.015 = 0.012 (two independent seed sets); 0.05 is 4 sd.
  Fixture f;
  ga::ThreadEvaluator threads(2);
  for (const double truth : {0.3, 0.6}) {
    const double target = f.Finds(truth, 99, 200, threads);
    const DetectionFit fit =
        FitDetectionMissRate([&](double d) { return f.At(d); }, f.genome, target, 200, 1, threads, 1e-3);
    EXPECT_NEAR(fit.miss_rate, truth, 0.05) << "target " << target;
    EXPECT_FALSE(fit.at_bound);
    EXPECT_NEAR(fit.achieved, target, 0.02 * target);
    EXPECT_GT(fit.at_zero, target);
  }
}

TEST(Calibration, TargetsBeyondWhatTheGridCanGiveStopAtTheBounds) {
  Fixture f;
  ga::ThreadEvaluator threads(2);
  const double perfect = f.Finds(0, 1, 20, threads);
  const DetectionFit more = FitDetectionMissRate([&](double d) { return f.At(d); }, f.genome, 2 * perfect, 20, 1, threads);
  EXPECT_TRUE(more.at_bound);
  EXPECT_EQ(more.miss_rate, 0.0);
  EXPECT_EQ(more.achieved, perfect);
  EXPECT_EQ(more.evaluations, 20);
  const DetectionFit none = FitDetectionMissRate([&](double d) { return f.At(d); }, f.genome, 0.0, 20, 1, threads);
  EXPECT_TRUE(none.at_bound);
  EXPECT_EQ(none.miss_rate, 0.999);
  EXPECT_THROW(FitDetectionMissRate([&](double d) { return f.At(d); }, f.genome, NAN, 20, 1, threads),
               std::invalid_argument);
}

}  // namespace
}  // namespace formica::experiments
