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

namespace formica::experiments {
namespace {

// Bins of a profile whose sd per axis is the line a d + b (and c d + e), as a grid of
// cell `cell` would measure it from events spread evenly over each 1 m bin (the rounding
// to cells added, cell² / 12, and the spread of distances, slope² / 12), each with n
// events at mean distance k + 0.5.
std::vector<ProfileBin> LineBins(double a, double b, double c, double e, double cell, int bins, double n) {
  std::vector<ProfileBin> out;
  for (int k = 0; k < bins; ++k) {
    ProfileBin p;
    p.from_m = k, p.to_m = k + 1, p.n = n, p.mean_d_m = k + 0.5;
    const double d = p.mean_d_m;
    const double spread_x = a * d + b > 0 ? a * a / 12 : 0, spread_y = c * d + e > 0 ? c * c / 12 : 0;
    p.sd_m[0] = std::sqrt(std::pow(std::max(a * d + b, 0.0), 2) + spread_x + cell * cell / 12);
    p.sd_m[1] = std::sqrt(std::pow(std::max(c * d + e, 0.0), 2) + spread_y + cell * cell / 12);
    out.push_back(p);
  }
  return out;
}

// Tests that the lab's line is fitted back from bins that lie on it (rounding to cells
// and the spread within bins included): each axis' slope and intercept within 1e-6 (the
// five rounds of the spread's correction converge to about 1e-8), the bins below a cell
// (those short of the root, whose sd the grid rounds away) left out.
TEST(Calibration, TheDistanceFitGivesBackTheLineTheBinsLieOn) {
  const std::vector<ProfileBin> bins = LineBins(0.164, -0.153, 0.045, 0.0932, 0.08, 7, 500);
  const DistanceFit f = FitDistanceError(bins, 0.08, 100, "localisation_error");
  EXPECT_TRUE(f.model.on);
  EXPECT_NEAR(f.model.slope[0], 0.164, 1e-6);
  EXPECT_NEAR(f.model.intercept_m[0], -0.153, 1e-6);
  EXPECT_NEAR(f.model.slope[1], 0.045, 1e-6);
  EXPECT_NEAR(f.model.intercept_m[1], 0.0932, 1e-6);
  EXPECT_EQ(f.bins_used[0], 6);  // 0-1 m: sd 0 on the line (its root is 0.93 m)
  EXPECT_EQ(f.bins_used[1], 7);
  EXPECT_EQ(f.bins_text[0], "1-2, 2-3, 3-4, 4-5, 5-6, 6-7 m");
  EXPECT_EQ(f.events_used[1], 3500);
}

// Tests what the fit leaves out and refuses: bins with fewer than 30 events and bins
// within two sd of the fence do not move it (whatever they hold); a falling line is fitted
// flat at the bins' weighted mean; fewer than two usable bins are refused, naming the profile.
TEST(Calibration, TheDistanceFitLeavesOutBinsItCannotTrust) {
  std::vector<ProfileBin> bins = LineBins(0.1, 0.05, 0.1, 0.05, 0.08, 5, 200);
  ProfileBin few = bins[1];
  few.n = 29, few.sd_m[0] = few.sd_m[1] = 3.0;  // too few events
  bins.push_back(few);
  ProfileBin far = bins[4];
  far.from_m = 9, far.to_m = 10, far.mean_d_m = 9.5, far.sd_m[0] = far.sd_m[1] = 0.2;  // 10 + 0.4 > fence 10
  bins.push_back(far);
  const DistanceFit f = FitDistanceError(bins, 0.08, 10, "travel_error");
  EXPECT_NEAR(f.model.slope[0], 0.1, 1e-6);
  EXPECT_NEAR(f.model.intercept_m[0], 0.05, 1e-6);
  EXPECT_EQ(f.bins_used[0], 5);

  const DistanceFit flat = FitDistanceError(LineBins(-0.02, 0.5, -0.02, 0.5, 0.08, 4, 100), 0.08, 100, "x");
  EXPECT_EQ(flat.model.slope[0], 0.0);
  EXPECT_GT(flat.model.intercept_m[0], 0.42);
  EXPECT_LT(flat.model.intercept_m[0], 0.49);

  try {
    FitDistanceError(LineBins(0.1, 0.05, 0.1, 0.05, 0.08, 1, 200), 0.08, 100, "travel_error");
    FAIL() << "one bin fitted";
  } catch (const std::runtime_error& e) {
    EXPECT_NE(std::string(e.what()).find("travel_error: 1 bin(s)"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace formica::experiments
