#pragma once
/// @file
/// The central-place foraging algorithm (CPFA) of docs/model.md §1: decisions only. It
/// includes nothing but src/core, so the same code drives grid and physics robots.

#include <array>
#include <memory>
#include <vector>

#include "core/plugin.h"

namespace formica::cpfa {

/// The nine evolved parameters. The field order is the genome order.
struct CpfaParams {
  double travel_give_up = 0;                 ///< p_st, probability per travel step
  double pheromone_give_up = 0;              ///< p_sp, probability per travel step to a pheromone
  double search_give_up = 0;                 ///< p_ss, probability per search step
  double uninformed_search_correlation = 0;  ///< ω, rad (std. dev. of an uninformed turn)
  double informed_search_decay = 0;          ///< λ_id, per informed turn
  double pheromone_laying_rate = 0;          ///< λ_lp, per neighbour in F(c)
  double pheromone_following_rate = 0;       ///< λ_fp, per neighbour
  double site_fidelity_rate = 0;             ///< λ_sf, per neighbour in F(c)
  double pheromone_decay_rate = 0;           ///< λ_pd, per tick

  /// The declarations, in genome order (names, symbols, units, initial distributions).
  static const std::vector<ParameterSpec>& Specs();
  /// Unpacks a validated genome.
  static CpfaParams FromGenome(const Genome& genome);
  /// Packs into a genome.
  Genome ToGenome() const;
};

/// F(c; λ) = 1 − e^(−λ (c + 1)): the chance used for laying, site fidelity and
/// (as its complement) following.
double F(int c, double lambda);

/// Standard deviation of a search turn, rad: ω uninformed; ω + (4π − ω)·e^(−λ_id·t)
/// informed, where t is the number of informed turns made so far in this search.
double TurnSigma(const CpfaParams& p, bool informed, int informed_turns);

/// Weight of a waypoint of the given age: e^(−λ_pd · age_ticks).
double WaypointWeight(double decay_rate_per_tick, double age_s);

/// Waypoints whose weight falls below this are pruned.
inline constexpr double kPruneWeight = 0.001;

/// A shared pheromone waypoint.
struct Waypoint {
  Vec2 p_W{0, 0};
  double laid_s = 0;
  double weight = 1;  ///< as of the last decay
};

/// The team's controllers for one evaluation (exposed for tests).
class CpfaTeam final : public TeamController {
 public:
  CpfaTeam(const CpfaParams& params, const TeamContext& context);

  Trip Begin(int robot, const Observation& obs) override;
  bool GiveUpTravel(int robot, const Observation& obs) override;
  void TravelGaveUp(int robot, const Observation& obs) override;
  void Arrived(int robot, const Observation& obs) override;
  SearchAction SearchStep(int robot, const Observation& obs) override;
  bool PrivateSearch() const override { return true; }  // its own mind and stream only
  void PickedUp(int robot, const Observation& obs, int neighbours) override;
  Trip AtNest(int robot, const Observation& obs, const NestVisit& visit) override;
  void AppendMetrics(Metrics& metrics) const override;
  /// "informed" (searching near a recorded find or a pheromone) or "uninformed".
  std::string TraceState(int robot) const override { return informed(robot) ? "informed" : "uninformed"; }
  /// The pheromone waypoints (weights as of their last decay).
  std::vector<TraceMark> TraceMarks() const override;

  /// Decays every waypoint to time `now_s` and removes those below kPruneWeight.
  void DecayAndPrune(double now_s);
  /// Picks a waypoint with probability proportional to weight; -1 if none.
  int Roulette(Rng& rng) const;

  const std::vector<Waypoint>& waypoints() const { return waypoints_; }
  std::vector<Waypoint>& mutable_waypoints() { return waypoints_; }
  Rng& rng(int robot) { return rng_[static_cast<std::size_t>(robot)]; }
  TripKind trip(int robot) const { return minds_[static_cast<std::size_t>(robot)].trip; }
  bool informed(int robot) const { return minds_[static_cast<std::size_t>(robot)].informed; }

 private:
  struct Mind {
    TripKind trip = TripKind::kUninformed;
    bool informed = false;
    int informed_turns = 0;
    double last_turn_s = 0;
    int neighbours = 0;
  };
  Trip EdgeTrip(Rng& rng) const;
  // Counts a trip for the metrics and gives it its give-up rule (its kind's chance
  // per step, drawn from rng(robot); never for a site-fidelity trip).
  Trip Issue(int robot, Trip t);

  // F(c, lambda) for c = 0..8 (a grid cell's neighbours) of the three rates, made once
  // per team; other counts (a camera's) are computed.
  static constexpr int kMaxTabledNeighbours = 8;
  using Tabled = std::array<double, kMaxTabledNeighbours + 1>;
  static double Chance(const Tabled& t, int c, double lambda) {
    return c >= 0 && c <= kMaxTabledNeighbours ? t[static_cast<std::size_t>(c)] : F(c, lambda);
  }

  CpfaParams p_;
  Tabled laying_{}, following_{}, fidelity_{};
  TeamContext ctx_;
  std::vector<Rng> rng_;
  std::vector<Mind> minds_;
  std::vector<Waypoint> waypoints_;
  // TurnSigma(p_, true, k) for k = 0.. as far as needed so far (each exp once).
  std::vector<double> informed_sigma_;
  // Per-evaluation counters reported as metrics.
  long pheromones_laid_ = 0, trips_pheromone_ = 0, trips_site_fidelity_ = 0, trips_uninformed_ = 0,
       travel_give_ups_ = 0, search_give_ups_ = 0, turns_ = 0;
};

/// The registered plug-in, id "formica.cpfa".
class CpfaPlugin final : public ControllerPlugin {
 public:
  std::string id() const override { return "formica.cpfa"; }
  std::string description() const override;
  const std::vector<ParameterSpec>& parameters() const override { return CpfaParams::Specs(); }
  std::unique_ptr<TeamController> MakeTeam(const Genome& genome,
                                           const TeamContext& context) const override;
};

}  // namespace formica::cpfa
