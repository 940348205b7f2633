#include "cpfa/cpfa_controller.h"

#include <cmath>
#include <numbers>

#include <gtest/gtest.h>

namespace formica::cpfa {
namespace {

constexpr double kPi = std::numbers::pi;

TeamContext Context(int robots = 1) {
  TeamContext c;
  c.robots = robots;
  c.seed = 99;
  return c;
}

Observation At(double ticks, Vec2 p = Vec2(0, 0)) {
  Observation o;
  o.time_s = TicksToSeconds(ticks);
  o.p_WR_est = p;
  o.at_nest = true;
  return o;
}

NestVisit Carrying(int c, Vec2 found) { return NestVisit{true, c, found}; }

// Tests that the genome's names, order and initial distributions are those of docs/model.md §1.
TEST(CpfaTest, ParameterDeclarations) {
  const auto& s = CpfaParams::Specs();
  const std::vector<std::string> names{"travel_give_up", "pheromone_give_up", "search_give_up",
                                       "uninformed_search_correlation", "informed_search_decay",
                                       "pheromone_laying_rate", "pheromone_following_rate",
                                       "site_fidelity_rate", "pheromone_decay_rate"};
  ASSERT_EQ(s.size(), names.size());
  for (std::size_t i = 0; i < names.size(); ++i) EXPECT_EQ(s[i].name, names[i]);
  EXPECT_EQ(s[3].initial.ToString(), InitialDistribution::Uniform(0, 4 * kPi).ToString());
  EXPECT_EQ(s[4].initial.ToString(), "Exp(rate 5)");
  EXPECT_EQ(s[8].initial.ToString(), "Exp(rate 10)");
  CpfaParams p;
  p.site_fidelity_rate = 3;
  p.pheromone_decay_rate = 0.25;
  EXPECT_EQ(CpfaParams::FromGenome(p.ToGenome()).site_fidelity_rate, 3);
  EXPECT_EQ(p.ToGenome().values[8], 0.25);
}

// Tests F(c) = 1 - e^(-lambda (c+1)) and the informed turn spread formula.
TEST(CpfaTest, Formulas) {
  EXPECT_DOUBLE_EQ(F(0, 1.0), 1 - std::exp(-1.0));
  EXPECT_DOUBLE_EQ(F(8, 0.5), 1 - std::exp(-4.5));
  EXPECT_DOUBLE_EQ(F(3, 0.0), 0.0);
  CpfaParams p;
  p.uninformed_search_correlation = 0.7;
  p.informed_search_decay = 0.2;
  EXPECT_DOUBLE_EQ(TurnSigma(p, false, 5), 0.7);
  EXPECT_DOUBLE_EQ(TurnSigma(p, true, 0), 4 * kPi);
  EXPECT_DOUBLE_EQ(TurnSigma(p, true, 3), 0.7 + (4 * kPi - 0.7) * std::exp(-0.6));
  EXPECT_DOUBLE_EQ(WaypointWeight(0.01, TicksToSeconds(100)), std::exp(-1.0));
}

// Tests that waypoints decay as e^(-lambda age) and are pruned below 0.001:
// with lambda = 0.01/tick the cut is at ln(1000)/0.01 = 690.8 ticks.
TEST(CpfaTest, DecayAndPrune) {
  CpfaParams p;
  p.pheromone_decay_rate = 0.01;
  CpfaTeam team(p, Context());
  team.mutable_waypoints().push_back(Waypoint{Vec2(1, 1), 0.0, 1.0});
  team.mutable_waypoints().push_back(Waypoint{Vec2(2, 2), TicksToSeconds(100), 1.0});
  team.DecayAndPrune(TicksToSeconds(690));
  ASSERT_EQ(team.waypoints().size(), 2u);
  EXPECT_NEAR(team.waypoints()[0].weight, std::exp(-6.9), 1e-12);
  EXPECT_NEAR(team.waypoints()[1].weight, std::exp(-5.9), 1e-12);
  team.DecayAndPrune(TicksToSeconds(691));
  ASSERT_EQ(team.waypoints().size(), 1u);
  EXPECT_EQ(team.waypoints()[0].p_W, Vec2(2, 2));
}

// Tests that the roulette picks waypoints in proportion to weight: chi-square
// over 60,000 picks of weights 1, 2, 5 (2 dof; 0.999 quantile 13.8).
TEST(CpfaTest, RouletteProportionalToWeight) {
  CpfaTeam team(CpfaParams{}, Context());
  for (double w : {1.0, 2.0, 5.0}) team.mutable_waypoints().push_back(Waypoint{Vec2(w, 0), 0, w});
  Rng rng(4);
  std::vector<int> count(3, 0);
  const int n = 60000;
  for (int i = 0; i < n; ++i) ++count[static_cast<std::size_t>(team.Roulette(rng))];
  double chi2 = 0;
  const double share[3] = {1 / 8.0, 2 / 8.0, 5 / 8.0};
  for (int k = 0; k < 3; ++k) chi2 += std::pow(count[k] - n * share[k], 2) / (n * share[k]);
  EXPECT_LT(chi2, 13.8);
  CpfaTeam empty(CpfaParams{}, Context());
  EXPECT_EQ(empty.Roulette(rng), -1);
}

// Fraction of `n` nest visits (carrying, c neighbours) that end in each trip kind,
// with the waypoint list reset to `waypoints` before each visit.
struct Shares {
  double pheromone = 0, site = 0, edge = 0, laid = 0;
};
Shares NestShares(const CpfaParams& p, int c, int waypoints, int n, bool carrying = true) {
  CpfaTeam team(p, Context());
  Shares s;
  for (int i = 0; i < n; ++i) {
    team.mutable_waypoints().clear();
    for (int k = 0; k < waypoints; ++k) team.mutable_waypoints().push_back(Waypoint{Vec2(3, 3), 100.0, 1});
    const Trip t = team.AtNest(0, At(100.0 / kTickSeconds), NestVisit{carrying, c, Vec2(-2, 1)});
    s.laid += static_cast<double>(team.waypoints().size()) > waypoints ? 1 : 0;
    s.pheromone += t.kind == TripKind::kPheromone;
    s.site += t.kind == TripKind::kSiteFidelity;
    s.edge += t.kind == TripKind::kUninformed;
  }
  s.pheromone /= n;
  s.site /= n;
  s.edge /= n;
  s.laid /= n;
  return s;
}
// 5 binomial standard errors at n draws.
double Tol(double p, int n) { return 5 * std::sqrt(p * (1 - p) / n) + 1e-9; }

// Tests the follow chance e^(-lambda_fp (c+1)) when one waypoint exists (no laying,
// no site fidelity, so the rest go to edge targets).
TEST(CpfaTest, FollowChance) {
  CpfaParams p;
  p.pheromone_following_rate = 0.3;
  p.pheromone_decay_rate = 0.0;
  const int n = 20000;
  const Shares s = NestShares(p, 2, 1, n);
  const double expect = std::exp(-0.3 * 3);
  EXPECT_NEAR(s.pheromone, expect, Tol(expect, n));
  EXPECT_NEAR(s.edge, 1 - expect, Tol(expect, n));
  EXPECT_EQ(s.site, 0.0);
  EXPECT_EQ(s.laid, 0.0);
}

// Tests the laying chance F(c; lambda_lp) and that the just-laid waypoint can be
// followed at once (lambda_fp = 0 makes following certain).
TEST(CpfaTest, LayingChanceAndJustLaidEligible) {
  CpfaParams p;
  p.pheromone_laying_rate = 0.4;
  const int n = 20000;
  const Shares s = NestShares(p, 1, 0, n);
  const double expect = F(1, 0.4);
  EXPECT_NEAR(s.laid, expect, Tol(expect, n));
  EXPECT_NEAR(s.pheromone, expect, Tol(expect, n));  // followed exactly when laid
  p.pheromone_laying_rate = 100;
  CpfaTeam sure(p, Context());
  const Trip t = sure.AtNest(0, At(5), Carrying(0, Vec2(-2, 1)));
  EXPECT_EQ(t.kind, TripKind::kPheromone);
  EXPECT_EQ(t.target_W, Vec2(-2, 1));
}

// Tests the site-fidelity chance F(c; lambda_sf) when there is no waypoint.
TEST(CpfaTest, SiteFidelityChance) {
  CpfaParams p;
  p.site_fidelity_rate = 0.25;
  const int n = 20000;
  const Shares s = NestShares(p, 4, 0, n);
  const double expect = F(4, 0.25);
  EXPECT_NEAR(s.site, expect, Tol(expect, n));
  EXPECT_NEAR(s.edge, 1 - expect, Tol(expect, n));
}

// Tests that a robot back without a resource always follows a waypoint if one
// is left (no lambda_fp test), else explores.
TEST(CpfaTest, GaveUpFollowsAnyWaypoint) {
  CpfaParams p;
  p.pheromone_following_rate = 50;  // would almost never follow after a find
  EXPECT_EQ(NestShares(p, 0, 1, 2000, false).pheromone, 1.0);
  EXPECT_EQ(NestShares(p, 0, 0, 2000, false).edge, 1.0);
}

// Tests the give-up tests per trip kind: p_st on uninformed trips, p_sp on
// pheromone trips, never on site-fidelity trips.
TEST(CpfaTest, TravelGiveUpPerTripKind) {
  CpfaParams p;
  p.travel_give_up = 1.0;
  p.pheromone_give_up = 0.0;
  p.site_fidelity_rate = 100;  // every find returns to its site
  CpfaTeam team(p, Context());
  team.Begin(0, At(0));
  EXPECT_EQ(team.trip(0), TripKind::kUninformed);
  EXPECT_TRUE(team.GiveUpTravel(0, At(1)));
  EXPECT_FALSE(team.informed(0));
  const Trip t = team.AtNest(0, At(10), Carrying(0, Vec2(1, 1)));
  ASSERT_EQ(t.kind, TripKind::kSiteFidelity);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(team.GiveUpTravel(0, At(11 + i)));
  team.Arrived(0, At(2000));
  EXPECT_TRUE(team.informed(0));
  team.mutable_waypoints().push_back(Waypoint{Vec2(3, 3), TicksToSeconds(2000), 1});
  const Trip ph = team.AtNest(0, At(2000), NestVisit{false, 0, Vec2()});
  ASSERT_EQ(ph.kind, TripKind::kPheromone);
  for (int i = 0; i < 1000; ++i) EXPECT_FALSE(team.GiveUpTravel(0, At(2001 + i)));
}

// Tests that a search turns on every third step (steps 4 ticks apart: the first
// turn when 12 ticks have passed since the last), with sigma by informedness.
TEST(CpfaTest, TurnsEveryThirdStep) {
  CpfaParams p;
  p.uninformed_search_correlation = 0.5;
  CpfaTeam team(p, Context());
  team.Begin(0, At(0));
  team.Arrived(0, At(0));
  std::vector<int> turned;
  for (int step = 1; step <= 12; ++step) {
    const SearchAction a = team.SearchStep(0, At(4.0 * step));
    EXPECT_FALSE(a.give_up);
    if (a.turn) {
      turned.push_back(step);
      EXPECT_LE(std::fabs(a.turn_rad), kPi);
    }
  }
  EXPECT_EQ(turned, (std::vector<int>{3, 6, 9, 12}));
}

// Tests that a search gives up with chance p_ss per step, without turning.
TEST(CpfaTest, SearchGiveUpChance) {
  CpfaParams p;
  p.search_give_up = 0.2;
  CpfaTeam team(p, Context());
  team.Begin(0, At(0));
  const int n = 20000;
  int gave = 0;
  for (int i = 0; i < n; ++i) {
    const SearchAction a = team.SearchStep(0, At(4.0 * i + 100));
    if (a.give_up) {
      ++gave;
      EXPECT_FALSE(a.turn);
    }
  }
  EXPECT_NEAR(gave / double(n), 0.2, Tol(0.2, n));
}

// Tests that informed turns spread as omega + (4 pi - omega) e^(-lambda_id t):
// the first informed turn's |angle| is clipped to pi far more often than an
// uninformed one's (sigma 4 pi vs 0.1).
TEST(CpfaTest, InformedTurnsAreWide) {
  CpfaParams p;
  p.uninformed_search_correlation = 0.1;
  p.informed_search_decay = 100;  // only the first informed turn is wide
  p.site_fidelity_rate = 100;
  int wide_first = 0, wide_second = 0;
  for (int k = 0; k < 400; ++k) {
    CpfaTeam team(p, [&] { TeamContext c = Context(); c.seed = static_cast<std::uint64_t>(k); return c; }());
    team.Begin(0, At(0));
    team.AtNest(0, At(1), Carrying(0, Vec2(1, 1)));
    team.Arrived(0, At(100));
    const SearchAction first = team.SearchStep(0, At(200));
    const SearchAction second = team.SearchStep(0, At(212));
    ASSERT_TRUE(first.turn && second.turn);
    wide_first += std::fabs(first.turn_rad) > 1.0;
    wide_second += std::fabs(second.turn_rad) > 1.0;
  }
  EXPECT_GT(wide_first, 300);  // P(|N(0, 4pi)| > 1) = 0.94
  EXPECT_LT(wide_second, 5);   // sigma ~ 0.1: P(|N| > 1) ~ 1e-23
}

// Tests that edge targets lie on the lattice's border, all four sides used.
TEST(CpfaTest, EdgeTargetsOnBorder) {
  CpfaTeam team(CpfaParams{}, Context());
  const ArenaGeometry arena;
  int sides[4] = {0, 0, 0, 0};
  for (int i = 0; i < 4000; ++i) {
    const Trip t = team.AtNest(0, At(i), NestVisit{false, 0, Vec2()});
    ASSERT_EQ(t.kind, TripKind::kUninformed);
    const Cell c = arena.WorldToCell(t.target_W);
    ASSERT_EQ(arena.CellToWorld(c), t.target_W);
    sides[0] += c.y == 0;
    sides[1] += c.x == 0;
    sides[2] += c.y == 89;
    sides[3] += c.x == 89;
    ASSERT_TRUE(c.x == 0 || c.y == 0 || c.x == 89 || c.y == 89);
  }
  for (int s : sides) EXPECT_NEAR(s / 4000.0, 0.25, 0.04);
}

}  // namespace
}  // namespace formica::cpfa
