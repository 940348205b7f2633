#include "random_walk/random_walk.h"

#include <algorithm>
#include <numbers>

namespace formica::random_walk {

namespace {
constexpr double kPi = std::numbers::pi;

class RandomWalkTeam final : public TeamController {
 public:
  RandomWalkTeam(double search_give_up, double turn_sigma, const TeamContext& ctx)
      : give_up_(search_give_up), sigma_(turn_sigma) {
    for (int i = 0; i < ctx.robots; ++i) {
      rng_.emplace_back(DeriveSeed(ctx.seed, StreamTag::kController, static_cast<std::uint64_t>(i)));
    }
  }
  // Every trip is a zero-length trip to where the robot stands: search from there.
  Trip Begin(int, const Observation& obs) override { return {TripKind::kUninformed, obs.p_WR_est}; }
  bool GiveUpTravel(int, const Observation&) override { return false; }
  void Arrived(int, const Observation&) override {}
  bool PrivateSearch() const override { return true; }  // its own stream only
  SearchAction SearchStep(int robot, const Observation&) override {
    Rng& r = rng_[static_cast<std::size_t>(robot)];
    SearchAction a;
    if (r.Bernoulli(give_up_)) {
      a.give_up = true;
      return a;
    }
    a.turn = true;
    a.turn_rad = std::clamp(r.Normal(0.0, sigma_), -kPi, kPi);
    return a;
  }
  void PickedUp(int, const Observation&, int) override {}
  Trip AtNest(int, const Observation& obs, const NestVisit&) override {
    return {TripKind::kUninformed, obs.p_WR_est};
  }

 private:
  double give_up_, sigma_;
  std::vector<Rng> rng_;
};
}  // namespace

std::string RandomWalkPlugin::description() const {
  return "baseline: correlated random walk from the nest, return when a resource is found or "
         "on giving up; no memory, no communication";
}

const std::vector<ParameterSpec>& RandomWalkPlugin::parameters() const {
  static const std::vector<ParameterSpec> specs{
      {"search_give_up", "p_ss", "probability per search step",
       "chance per search step to give up and return to the nest",
       InitialDistribution::Uniform(0, 0.01)},
      {"turn_sigma", "sigma", "rad", "standard deviation of the turn before each search step",
       InitialDistribution::Uniform(0, kPi)},
  };
  return specs;
}

std::unique_ptr<TeamController> RandomWalkPlugin::MakeTeam(const Genome& genome,
                                                           const TeamContext& context) const {
  FORMICA_THROW_UNLESS(genome.values.size() == 2, genome.values.size());
  return std::make_unique<RandomWalkTeam>(genome.values[0], genome.values[1], context);
}

}  // namespace formica::random_walk
