#include "cpfa/cpfa_controller.h"

#include <algorithm>
#include <cmath>
#include <numbers>

namespace formica::cpfa {

namespace {
constexpr double kPi = std::numbers::pi;

// The one list of the genome: name, symbol, unit, meaning, initial distribution,
// and the field it maps to. Load, save, log and the GA all go through it.
struct Field {
  ParameterSpec spec;
  double CpfaParams::*member;
};

const std::vector<Field>& Fields() {
  using D = InitialDistribution;
  static const std::vector<Field> fields{
      {{"travel_give_up", "p_st", "probability per travel step",
        "chance per travel step to stop travelling and start an uninformed search", D::Uniform(0, 1)},
       &CpfaParams::travel_give_up},
      {{"pheromone_give_up", "p_sp", "probability per travel step",
        "chance per travel step towards a pheromone to abandon it and search", D::Uniform(0, 1)},
       &CpfaParams::pheromone_give_up},
      {{"search_give_up", "p_ss", "probability per search step",
        "chance per search step to give up and return to the nest", D::Uniform(0, 1)},
       &CpfaParams::search_give_up},
      {{"uninformed_search_correlation", "omega", "rad",
        "standard deviation of the turn of an uninformed walk", D::Uniform(0, 4 * kPi)},
       &CpfaParams::uninformed_search_correlation},
      {{"informed_search_decay", "lambda_id", "per informed turn",
        "decay of the informed walk's extra turn spread", D::Exponential(5)},
       &CpfaParams::informed_search_decay},
      {{"pheromone_laying_rate", "lambda_lp", "per neighbour, in F(c)",
        "F(c) = 1 - exp(-lambda (c+1)) is the chance to lay a pheromone", D::Exponential(1)},
       &CpfaParams::pheromone_laying_rate},
      {{"pheromone_following_rate", "lambda_fp", "per neighbour",
        "exp(-lambda (c+1)) is the chance to follow a pheromone", D::Exponential(1)},
       &CpfaParams::pheromone_following_rate},
      {{"site_fidelity_rate", "lambda_sf", "per neighbour, in F(c)",
        "F(c) is the chance to return to the found site", D::Exponential(1)},
       &CpfaParams::site_fidelity_rate},
      {{"pheromone_decay_rate", "lambda_pd", "per tick (1 tick = 1800/6750 s)",
        "pheromone weight decays as exp(-lambda * age)", D::Exponential(10)},
       &CpfaParams::pheromone_decay_rate},
  };
  return fields;
}
}  // namespace

const std::vector<ParameterSpec>& CpfaParams::Specs() {
  static const std::vector<ParameterSpec> specs = [] {
    std::vector<ParameterSpec> s;
    for (const Field& f : Fields()) s.push_back(f.spec);
    return s;
  }();
  return specs;
}

CpfaParams CpfaParams::FromGenome(const Genome& genome) {
  FORMICA_THROW_UNLESS(genome.values.size() == Fields().size(), genome.values.size());
  CpfaParams p;
  for (std::size_t i = 0; i < Fields().size(); ++i) p.*(Fields()[i].member) = genome.values[i];
  return p;
}

Genome CpfaParams::ToGenome() const {
  Genome g;
  for (const Field& f : Fields()) g.values.push_back(this->*(f.member));
  return g;
}

double F(int c, double lambda) { return 1.0 - std::exp(-lambda * (c + 1)); }

double TurnSigma(const CpfaParams& p, bool informed, int informed_turns) {
  const double omega = p.uninformed_search_correlation;
  if (!informed) return omega;
  return omega + (4 * kPi - omega) * std::exp(-p.informed_search_decay * informed_turns);
}

double WaypointWeight(double decay_rate_per_tick, double age_s) {
  return std::exp(-decay_rate_per_tick * SecondsToTicks(age_s));
}

CpfaTeam::CpfaTeam(const CpfaParams& params, const TeamContext& context)
    : p_(params), ctx_(context), minds_(static_cast<std::size_t>(context.robots)) {
  for (int c = 0; c <= kMaxTabledNeighbours; ++c) {
    laying_[static_cast<std::size_t>(c)] = F(c, p_.pheromone_laying_rate);
    following_[static_cast<std::size_t>(c)] = F(c, p_.pheromone_following_rate);
    fidelity_[static_cast<std::size_t>(c)] = F(c, p_.site_fidelity_rate);
  }
  rng_.reserve(minds_.size());
  for (int i = 0; i < context.robots; ++i) {
    rng_.emplace_back(DeriveSeed(context.seed, StreamTag::kController, static_cast<std::uint64_t>(i)));
  }
}

Trip CpfaTeam::EdgeTrip(Rng& rng) const {
  // One of the four sides with chance 1/4, then a uniform cell along it.
  const int n = ctx_.arena.cells;
  const int side = static_cast<int>(rng.UniformInt(4));
  const int along = static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(n)));
  Cell c;
  switch (side) {
    case 0: c = {along, 0}; break;
    case 1: c = {0, along}; break;
    case 2: c = {along, n - 1}; break;
    default: c = {n - 1, along}; break;
  }
  return Trip{TripKind::kUninformed, ctx_.arena.CellToWorld(c)};
}

Trip CpfaTeam::Issue(int robot, Trip t) {
  // The world draws the give-ups that GiveUpTravel would, from the same stream.
  switch (t.kind) {
    case TripKind::kUninformed:
      ++trips_uninformed_;
      t.give_up = {TravelGiveUp::Rule::kChance, p_.travel_give_up, &rng(robot)};
      break;
    case TripKind::kPheromone:
      ++trips_pheromone_;
      t.give_up = {TravelGiveUp::Rule::kChance, p_.pheromone_give_up, &rng(robot)};
      break;
    case TripKind::kSiteFidelity:
      ++trips_site_fidelity_;
      t.give_up = {TravelGiveUp::Rule::kNever, 0.0, nullptr};
      break;
  }
  return t;
}

Trip CpfaTeam::Begin(int robot, const Observation&) {
  Mind& m = minds_[static_cast<std::size_t>(robot)];
  m = Mind{};
  const Trip t = EdgeTrip(rng(robot));
  m.trip = t.kind;
  return Issue(robot, t);
}

bool CpfaTeam::GiveUpTravel(int robot, const Observation& obs) {
  Mind& m = minds_[static_cast<std::size_t>(robot)];
  double chance = 0;
  switch (m.trip) {
    case TripKind::kUninformed: chance = p_.travel_give_up; break;
    case TripKind::kPheromone: chance = p_.pheromone_give_up; break;
    case TripKind::kSiteFidelity: return false;  // a site-fidelity trip never gives up
  }
  if (!rng(robot).Bernoulli(chance)) return false;
  TravelGaveUp(robot, obs);
  return true;
}

void CpfaTeam::TravelGaveUp(int robot, const Observation&) {
  minds_[static_cast<std::size_t>(robot)].informed = false;
  ++travel_give_ups_;
}

void CpfaTeam::Arrived(int robot, const Observation&) {
  Mind& m = minds_[static_cast<std::size_t>(robot)];
  m.informed = m.trip != TripKind::kUninformed;
  m.informed_turns = 0;
}

SearchAction CpfaTeam::SearchStep(int robot, const Observation& obs) {
  Mind& m = minds_[static_cast<std::size_t>(robot)];
  Rng& r = rng(robot);
  SearchAction a;
  // Give up first: no turn, no move.
  if (r.Bernoulli(p_.search_give_up)) {
    a.give_up = true;
    ++search_give_ups_;
    return a;
  }
  // Turn every third search step: when three step periods have passed since the
  // last turn (the stamp is never reset, so a new search usually turns at once).
  const double turn_period = 3 * ctx_.search_step_period_s;
  if (obs.time_s - m.last_turn_s >= turn_period - 1e-9 * turn_period) {
    double sigma = p_.uninformed_search_correlation;  // TurnSigma(p_, false, ...)
    if (m.informed) {
      const auto k = static_cast<std::size_t>(m.informed_turns);
      while (informed_sigma_.size() <= k) {
        informed_sigma_.push_back(TurnSigma(p_, true, static_cast<int>(informed_sigma_.size())));
      }
      sigma = informed_sigma_[k];
    }
    if (m.informed) ++m.informed_turns;
    a.turn = true;
    a.turn_rad = std::clamp(r.Normal(0.0, sigma), -kPi, kPi);
    m.last_turn_s = obs.time_s;
    ++turns_;
  }
  return a;
}

void CpfaTeam::PickedUp(int robot, const Observation&, int neighbours) {
  minds_[static_cast<std::size_t>(robot)].neighbours = neighbours;
}

std::vector<TraceMark> CpfaTeam::TraceMarks() const {
  std::vector<TraceMark> out;
  out.reserve(waypoints_.size());
  for (const Waypoint& w : waypoints_) out.push_back(TraceMark{w.p_W, w.laid_s, w.weight});
  return out;
}

void CpfaTeam::DecayAndPrune(double now_s) {
  for (Waypoint& w : waypoints_) w.weight = WaypointWeight(p_.pheromone_decay_rate, now_s - w.laid_s);
  std::erase_if(waypoints_, [](const Waypoint& w) { return w.weight < kPruneWeight; });
}

int CpfaTeam::Roulette(Rng& rng) const {
  if (waypoints_.empty()) return -1;
  double total = 0;
  for (const Waypoint& w : waypoints_) total += w.weight;
  const double u = rng.Uniform() * total;
  double acc = 0;
  for (std::size_t i = 0; i < waypoints_.size(); ++i) {
    acc += waypoints_[i].weight;
    if (u < acc) return static_cast<int>(i);
  }
  return static_cast<int>(waypoints_.size()) - 1;
}

Trip CpfaTeam::AtNest(int robot, const Observation& obs, const NestVisit& visit) {
  Mind& m = minds_[static_cast<std::size_t>(robot)];
  Rng& r = rng(robot);
  Trip t;
  if (visit.carrying) {
    const int c = visit.neighbours;
    // Lay a pheromone at the recorded location with chance F(c; λ_lp).
    if (r.Bernoulli(Chance(laying_, c, p_.pheromone_laying_rate))) {
      waypoints_.push_back(Waypoint{visit.found_W_est, obs.time_s, 1.0});
      ++pheromones_laid_;
    }
    DecayAndPrune(obs.time_s);
    const int pick = Roulette(r);
    if (pick >= 0 && r.Uniform() > Chance(following_, c, p_.pheromone_following_rate)) {
      t = Trip{TripKind::kPheromone, waypoints_[static_cast<std::size_t>(pick)].p_W};
    } else if (r.Bernoulli(Chance(fidelity_, c, p_.site_fidelity_rate))) {
      t = Trip{TripKind::kSiteFidelity, visit.found_W_est};
    } else {
      t = EdgeTrip(r);
    }
  } else {
    // Gave up: follow a pheromone if any is left (no λ_fp test), else explore.
    DecayAndPrune(obs.time_s);
    const int pick = Roulette(r);
    t = pick >= 0 ? Trip{TripKind::kPheromone, waypoints_[static_cast<std::size_t>(pick)].p_W}
                  : EdgeTrip(r);
  }
  m.trip = t.kind;
  m.informed = false;
  return Issue(robot, t);
}

void CpfaTeam::AppendMetrics(Metrics& metrics) const {
  metrics.push_back({"pheromones_laid", static_cast<double>(pheromones_laid_)});
  metrics.push_back({"trips_pheromone", static_cast<double>(trips_pheromone_)});
  metrics.push_back({"trips_site_fidelity", static_cast<double>(trips_site_fidelity_)});
  metrics.push_back({"trips_uninformed", static_cast<double>(trips_uninformed_)});
  metrics.push_back({"travel_give_ups", static_cast<double>(travel_give_ups_)});
  metrics.push_back({"search_give_ups", static_cast<double>(search_give_ups_)});
  metrics.push_back({"search_turns", static_cast<double>(turns_)});
}

std::string CpfaPlugin::description() const {
  return "central-place foraging algorithm (Hecker et al. 2013): site fidelity, pheromone "
         "waypoints, correlated random walks; 9 evolvable parameters";
}

std::unique_ptr<TeamController> CpfaPlugin::MakeTeam(const Genome& genome,
                                                     const TeamContext& context) const {
  return std::make_unique<CpfaTeam>(CpfaParams::FromGenome(genome), context);
}

}  // namespace formica::cpfa
