#include <cmath>
#include <filesystem>
#include <mutex>
#include <set>
#include <sstream>

#include <gtest/gtest.h>

#include "core/hash.h"
#include "core/io.h"
#include "cpfa/cpfa_controller.h"
#include "ga/cmaes_optimizer.h"
#include "ga/evolution.h"
#include "ga/failures.h"
#include "ga/study_ga.h"
#include "tests/test_worlds.h"

namespace formica::ga {
namespace {

namespace fs = std::filesystem;
const std::vector<ParameterSpec>& Specs() { return cpfa::CpfaParams::Specs(); }

OptimizerSettings Settings(int population, std::uint64_t seed = 1) {
  OptimizerSettings s;
  s.population = population;
  s.seed = seed;
  return s;
}

fs::path Scratch(const std::string& name) {
  fs::path d = fs::path(FORMICA_BINARY_DIR) / "test-out" / "ga" / name;
  fs::remove_all(d);
  return d;
}

// Tests the tournament rule: the larger fitness wins, a tie goes to the second drawn.
TEST(StudyGaTest, TournamentRule) {
  const std::vector<double> f{3, 5, 5};
  EXPECT_EQ(TournamentWinner(0, 1, f), 1u);
  EXPECT_EQ(TournamentWinner(1, 0, f), 1u);
  EXPECT_EQ(TournamentWinner(1, 2, f), 2u);  // tie: second drawn
  EXPECT_EQ(TournamentWinner(2, 1, f), 1u);
}

// Tests that a tournament draws two distinct teams: of two teams the fitter
// always wins (a pair drawn twice from the same team would let the weaker win).
TEST(StudyGaTest, TournamentPairsAreDistinct) {
  StudyGa ga(Specs(), Settings(2));
  for (int i = 0; i < 5000; ++i) EXPECT_EQ(ga.Tournament({1.0, 0.0}), 0u);
}

// Tests independent assortment: a gene comes from parent 2 about 10% of the
// time (180,000 genes; 5 binomial standard errors = 0.0035).
TEST(StudyGaTest, CrossoverTakesParentTwoTenPercent) {
  OptimizerSettings s = Settings(10);
  s.mutation_rate = 0;
  StudyGa ga(Specs(), s);
  const Genome p1{std::vector<double>(9, 1.0)}, p2{std::vector<double>(9, 2.0)};
  int from2 = 0, n = 0;
  for (int i = 0; i < 20000; ++i) {
    for (double v : ga.Breed(p1, p2).values) {
      from2 += v == 2.0;
      ++n;
    }
  }
  EXPECT_NEAR(from2 / double(n), 0.10, 5 * std::sqrt(0.09 / n));
}

// Tests relative mutation: a mutated gene v gets N(0, 0.05|v|) added (the sd of
// 20,000 mutants of 10 is within 5% of 0.5), a gene at 0 never changes, and
// about 10% of genes mutate.
TEST(StudyGaTest, MutationIsRelativeAndKeepsZero) {
  OptimizerSettings s = Settings(10);
  s.crossover_rate = 0;
  s.mutation_rate = 1.0;
  StudyGa all(Specs(), s);
  Genome p{std::vector<double>(9, 10.0)};
  p.values[4] = 0.0;
  double ss = 0;
  int n = 0;
  for (int i = 0; i < 20000; ++i) {
    const Genome c = all.Breed(p, p);
    EXPECT_EQ(c.values[4], 0.0);
    ss += (c.values[0] - 10) * (c.values[0] - 10);
    ++n;
  }
  EXPECT_NEAR(std::sqrt(ss / n), 0.5, 0.025);
  s.mutation_rate = 0.1;
  StudyGa some(Specs(), s);
  int changed = 0, genes = 0;
  for (int i = 0; i < 20000; ++i) {
    for (double v : some.Breed(p, p).values) {
      changed += v != 10.0 && v != 0.0;
      ++genes;
    }
  }
  EXPECT_NEAR(changed / (genes * 8.0 / 9.0), 0.10, 5 * std::sqrt(0.09 / (genes * 8.0 / 9.0)));
}

// Tests no elitism: the best team's exact genome is often absent from the next
// generation (in most of 20 seeded trials), and the population size is kept.
TEST(StudyGaTest, NoElitismBestCanBeLost) {
  int lost = 0;
  for (std::uint64_t seed = 0; seed < 20; ++seed) {
    StudyGa ga(Specs(), Settings(100, seed));
    std::vector<double> fitness(100, 1.0);
    fitness[17] = 100.0;
    const Genome best = ga.population()[17];
    ga.Tell(fitness);
    ASSERT_EQ(ga.population().size(), 100u);
    bool found = false;
    for (const Genome& g : ga.population()) found = found || g == best;
    lost += !found;
  }
  EXPECT_GE(lost, 10);
}

// Tests that the first population follows the declared initial distributions
// (means of U(0,1) and Exp(rate 10) genes over 5,000 teams within 5 standard errors).
TEST(StudyGaTest, InitialPopulation) {
  StudyGa ga(Specs(), Settings(5000));
  double p_st = 0, decay = 0;
  for (const Genome& g : ga.population()) {
    p_st += g.values[0];
    decay += g.values[8];
  }
  EXPECT_NEAR(p_st / 5000, 0.5, 5 * std::sqrt(1 / 12.0 / 5000));
  EXPECT_NEAR(decay / 5000, 0.1, 5 * 0.1 / std::sqrt(5000.0));
}

// Tests that genomes given to start from take the first places of the GA's first
// population, in order, and that the other places are those of an unseeded run.
TEST(StudyGaTest, InitialGenomesTakeTheFirstPlaces) {
  const StudyGa plain(Specs(), Settings(6, 4));
  OptimizerSettings s = Settings(6, 4);
  Genome a, b;
  for (std::size_t j = 0; j < Specs().size(); ++j) {
    a.values.push_back(0.01 * static_cast<double>(j + 1));
    b.values.push_back(0.5 + 0.01 * static_cast<double>(j));
  }
  s.initial = {a, b};
  const StudyGa seeded(Specs(), s);
  ASSERT_EQ(seeded.population().size(), 6u);
  EXPECT_EQ(seeded.population()[0], a);
  EXPECT_EQ(seeded.population()[1], b);
  for (std::size_t i = 2; i < 6; ++i) EXPECT_EQ(seeded.population()[i], plain.population()[i]) << i;
  EXPECT_NE(seeded.population()[0], plain.population()[0]);
  // More genomes than places, or a genome of another length, is a caller's error.
  s.initial.assign(7, a);
  EXPECT_THROW(StudyGa(Specs(), s), std::logic_error);
  s.initial = {Genome{{0.1}}};
  EXPECT_THROW(StudyGa(Specs(), s), std::logic_error);
}

// Tests that an optimiser's saved state continues exactly like the original.
TEST(OptimizerTest, StateRoundTripContinuesIdentically) {
  for (const std::string id : {"ga", "cmaes"}) {
    auto a = MakeOptimizer(id, Specs(), Settings(12, 3));
    std::vector<double> f(12);
    for (int g = 0; g < 3; ++g) {
      for (std::size_t i = 0; i < f.size(); ++i) f[i] = std::fmod(a->population()[i].values[0] * 97.0 + i, 13.0);
      a->Tell(f);
    }
    auto b = MakeOptimizer(id, Specs(), Settings(12, 3));
    b->LoadState(a->SaveState());
    for (int g = 0; g < 3; ++g) {
      ASSERT_EQ(a->population(), b->population()) << id << " generation " << g;
      for (std::size_t i = 0; i < f.size(); ++i) f[i] = std::fmod(a->population()[i].values[1] * 31.0 + i, 7.0);
      a->Tell(f);
      b->Tell(f);
    }
    EXPECT_EQ(a->SaveState(), b->SaveState()) << id;
    EXPECT_THROW(b->LoadState("nonsense"), std::runtime_error);
  }
}

// Tests that CMA-ES keeps its samples inside the search box.
TEST(OptimizerTest, CmaesStaysInBox) {
  CmaesOptimizer opt(Specs(), Settings(10, 5));
  std::vector<double> f(10);
  for (int g = 0; g < 5; ++g) {
    for (const Genome& x : opt.population()) {
      for (std::size_t j = 0; j < x.values.size(); ++j) {
        ASSERT_GE(x.values[j], 0.0);
        ASSERT_LE(x.values[j], opt.upper()[j]);
      }
    }
    for (std::size_t i = 0; i < f.size(); ++i) f[i] = -std::abs(opt.population()[i].values[2] - 0.1);
    opt.Tell(f);
  }
}

// Tests that generation seeds share layouts across teams and differ by generation and evaluation.
TEST(EvolutionTest, LayoutsSharedWithinGeneration) {
  EXPECT_EQ(GenerationSeeds(1, 4, 0, 2).layout, GenerationSeeds(1, 4, 99, 2).layout);
  EXPECT_NE(GenerationSeeds(1, 4, 0, 2).behaviour, GenerationSeeds(1, 4, 99, 2).behaviour);
  EXPECT_NE(GenerationSeeds(1, 4, 0, 2).layout, GenerationSeeds(1, 5, 0, 2).layout);
  EXPECT_NE(GenerationSeeds(1, 4, 0, 2).layout, GenerationSeeds(1, 4, 0, 3).layout);
}

EvolutionOptions Small(const fs::path& dir, const std::string& optimizer = "ga") {
  EvolutionOptions o;
  o.world_file = "test-world.yaml";
  o.optimizer = optimizer;
  o.generations = 6;
  o.evaluations = 2;
  o.settings = Settings(10, 7);
  o.out_dir = dir.string();
  return o;
}

// Tests that a small run's outputs are byte-identical for 1 and 2 threads and when repeated.
TEST(EvolutionTest, SameFilesAnyThreadCount) {
  const WorldSpec w = testing::DefaultGridWorld();
  for (const std::string opt : {"ga", "cmaes"}) {
    std::string csv, best;
    for (int threads : {1, 2, 2}) {
      const fs::path dir = Scratch("threads-" + opt + std::to_string(threads) + (csv.empty() ? "a" : "b"));
      ThreadEvaluator ev(threads);
      RunEvolution(Small(dir, opt), w, ev);
      const std::string c = ReadFile((dir / "generations.csv").string());
      const std::string b = ReadFile((dir / "best.yaml").string());
      if (csv.empty()) {
        csv = c;
        best = b;
        EXPECT_EQ(std::count(c.begin(), c.end(), '\n'), 7);
      } else {
        EXPECT_EQ(c, csv) << opt;
        EXPECT_EQ(b, best) << opt;
      }
    }
  }
}

// Tests that a logged genome matches its fitness: generation 1's best genome,
// found in the GA's (reproducible) first population, re-evaluated with that
// team's seeds gives exactly the logged best fitness.
TEST(EvolutionTest, LoggedGenomeMatchesFitness) {
  const WorldSpec w = testing::DefaultGridWorld();
  const fs::path dir = Scratch("matches");
  ThreadEvaluator ev(2);
  EvolutionOptions o = Small(dir);
  o.generations = 1;
  const GenerationRecord r = RunEvolution(o, w, ev);
  const StudyGa first(Specs(), o.settings);
  int team = -1;
  for (std::size_t t = 0; t < first.population().size(); ++t) {
    if (first.population()[t] == r.best_genome) team = static_cast<int>(t);
  }
  ASSERT_GE(team, 0);
  double f = 0;
  for (int e = 0; e < o.evaluations; ++e) f += Evaluate(w, r.best_genome, GenerationSeeds(o.settings.seed, 0, team, e)).collected;
  EXPECT_EQ(f, r.best);
  EXPECT_GT(r.best, 0);
}

// Tests that an existing run is not overwritten without --resume, and that a
// mismatched or corrupt checkpoint is refused with nothing overwritten.
TEST(EvolutionTest, CheckpointGuards) {
  const WorldSpec w = testing::DefaultGridWorld();
  const fs::path dir = Scratch("guards");
  ThreadEvaluator ev(1);
  EvolutionOptions o = Small(dir);
  o.generations = 2;
  RunEvolution(o, w, ev);
  const std::string csv = ReadFile((dir / "generations.csv").string());
  EXPECT_THROW(RunEvolution(o, w, ev), ConfigError);
  EvolutionOptions other = o;
  other.resume = true;
  other.settings.seed = 8;
  try {
    RunEvolution(other, w, ev);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_EQ(e.field(), "seed");
  }
  // Flip one byte in the checkpoint.
  std::string ck = ReadFile((dir / "checkpoint").string());
  ck[ck.size() / 2] ^= 1;
  WriteFileAtomic((dir / "checkpoint").string(), ck);
  o.resume = true;
  try {
    RunEvolution(o, w, ev);
    FAIL();
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("corrupt"), std::string::npos);
  }
  EXPECT_EQ(ReadFile((dir / "generations.csv").string()), csv);
}

// Stops a run by throwing after a given generation (its files are written by then).
struct StopAfter final : EvolutionObserver {
  int stop;
  explicit StopAfter(int s) : stop(s) {}
  void OnGeneration(const GenerationRecord& r, int, double, double) override {
    if (r.generation == stop) throw std::runtime_error("stopped");
  }
};

// Tests that the genomes a run starts from are part of its checkpoint's identity: a run
// started from genomes resumes only from the same ones, and a run started without them
// does not resume with them.
TEST(EvolutionTest, InitialGenomesMustMatchOnResume) {
  const WorldSpec w = testing::DefaultGridWorld();
  ThreadEvaluator ev(1);
  Genome a;
  for (std::size_t j = 0; j < Specs().size(); ++j) a.values.push_back(0.02 * static_cast<double>(j + 1));
  Genome b = a;
  b.values[3] = 1.5;
  auto field_of = [&](const EvolutionOptions& o) {
    try {
      RunEvolution(o, w, ev);
    } catch (const ConfigError& e) {
      return e.field();
    }
    return std::string("(resumed)");
  };
  const fs::path seeded_dir = Scratch("initial-seeded");
  EvolutionOptions seeded = Small(seeded_dir);
  seeded.generations = 2;
  seeded.settings.initial = {a};
  StopAfter stop(1);
  EXPECT_THROW(RunEvolution(seeded, w, ev, &stop), std::runtime_error);
  seeded.resume = true;
  EvolutionOptions without = seeded;
  without.settings.initial.clear();
  EXPECT_EQ(field_of(without), "initial");
  EvolutionOptions other = seeded;
  other.settings.initial = {b};
  EXPECT_EQ(field_of(other), "initial");
  EXPECT_EQ(field_of(seeded), "(resumed)");
  // Resumed, the run is the one made in one go.
  const fs::path whole_dir = Scratch("initial-whole");
  EvolutionOptions whole = seeded;
  whole.resume = false;
  whole.out_dir = whole_dir.string();
  RunEvolution(whole, w, ev);
  EXPECT_EQ(ReadFile((whole_dir / "generations.csv").string()), ReadFile((seeded_dir / "generations.csv").string()));
  // A run made without genomes to start from does not resume with some.
  const fs::path plain_dir = Scratch("initial-plain");
  EvolutionOptions plain = Small(plain_dir);
  plain.generations = 1;
  RunEvolution(plain, w, ev);
  EvolutionOptions plain_resumed_with = plain;
  plain_resumed_with.resume = true;
  plain_resumed_with.settings.initial = {a};
  EXPECT_EQ(field_of(plain_resumed_with), "initial");
}


// An evaluator whose evaluations of team 0 fail (as a physics blow-up would), all of
// them (`every` true) or only its first of each generation; the rest run for real.
struct FailingEvaluator final : BatchEvaluator {
  ThreadEvaluator inner{1};
  bool all_teams = false;  // every evaluation of every team fails
  std::vector<EvaluationResult> EvaluateAll(const WorldSpec& w, const std::vector<Genome>& g,
                                            const std::vector<EvaluationTask>& tasks) override {
    std::vector<EvaluationResult> r = inner.EvaluateAll(w, g, tasks);
    for (std::size_t k = 0; k < tasks.size(); ++k) {
      if (all_teams || (tasks[k].genome == 0 && k % 2 == 0)) {
        r[k].ok = false;
        r[k].failure = "robot 3 at t = 12 s: left the arena";
      }
    }
    return r;
  }
  int parallelism() const override { return 1; }
};

// Tests the failed-evaluation policy in evolve: by default a generation with a failure
// is refused (EvaluationsFailed naming the generation, the team and the reason, nothing
// recorded); within --max-failed it is counted in generations.csv and the failed
// evaluation is not scored (the team's completed one is scaled to both); where every
// evaluation fails the run stops whatever the rule.
TEST(EvolutionTest, FailedEvaluationsFollowThePolicy) {
  const WorldSpec w = testing::DefaultGridWorld();
  FailingEvaluator ev;
  const fs::path dir = Scratch("failing");
  EvolutionOptions o = Small(dir);
  o.generations = 2;
  try {
    RunEvolution(o, w, ev);
    FAIL();
  } catch (const EvaluationsFailed& e) {
    const std::string m = e.what();
    EXPECT_NE(m.find("generation 1: 1 of 20 evaluations failed"), std::string::npos) << m;
    EXPECT_NE(m.find("team 0, evaluation 0: robot 3 at t = 12 s: left the arena"), std::string::npos) << m;
  }
  EXPECT_FALSE(fs::exists(dir / "generations.csv"));
  EXPECT_FALSE(fs::exists(dir / "checkpoint"));

  // Within the rule: counted, reported, and team 0 scored on its one completed evaluation.
  const fs::path ok_dir = Scratch("failing-allowed");
  EvolutionOptions allowed = Small(ok_dir);
  allowed.generations = 1;
  allowed.failures.max_failed = 0.1;
  std::ostringstream warnings;
  allowed.warnings = &warnings;
  const GenerationRecord r = RunEvolution(allowed, w, ev);
  EXPECT_EQ(r.failed, 1);
  EXPECT_NE(warnings.str().find("generation 1: 1 of 20 evaluations failed (within --max-failed 0.1)"), std::string::npos)
      << warnings.str();
  std::istringstream csv(ReadFile((ok_dir / "generations.csv").string()));
  std::string header, row;
  std::getline(csv, header);
  std::getline(csv, row);
  EXPECT_EQ(ParseGenerationRow(row, Specs().size()).failed, 1);
  // Team 0's fitness: twice its second evaluation, which ran.
  StudyGa ga(Specs(), allowed.settings);
  const double second = Evaluate(w, ga.population()[0], GenerationSeeds(allowed.settings.seed, 0, 0, 1)).collected;
  double sum = 0;
  for (std::size_t t = 0; t < ga.population().size(); ++t) {
    for (int e = 0; e < 2; ++e) {
      sum += t == 0 ? second : Evaluate(w, ga.population()[t], GenerationSeeds(allowed.settings.seed, 0, static_cast<int>(t), e)).collected;
    }
  }
  EXPECT_DOUBLE_EQ(r.mean, sum / 10);

  // Everything failed: nothing to score, whatever --max-failed says.
  ev.all_teams = true;
  EvolutionOptions all = Small(Scratch("failing-all"));
  all.failures.max_failed = 1;
  EXPECT_THROW(RunEvolution(all, w, ev), EvaluationsFailed);
}

// Tests that a table row whose cells are not numbers, or whose genes are not finite, is
// refused naming the column (issue 33, class 13), never read as 0; an empty statistic (one
// team has no sd) reads as NaN.
TEST(EvolutionTest, GenerationRowsAreReadWhole) {
  const std::size_t genes = 2;
  const std::string good = "1,8,10,5,,5,2.5,,0,0.1,0.2,0.3,0.4";
  const GenerationRecord r = ParseGenerationRow(good, genes);
  EXPECT_EQ(r.generation, 1);
  EXPECT_TRUE(std::isnan(r.sd));
  EXPECT_EQ(r.mean_genome.values[1], 0.4);
  auto refusal = [&](const std::string& row) {
    try {
      ParseGenerationRow(row, genes);
    } catch (const std::runtime_error& e) {
      return std::string(e.what());
    }
    return std::string();
  };
  EXPECT_NE(refusal("1,8,ten,5,,5,2.5,,0,0.1,0.2,0.3,0.4").find("column 3 is not a number ('ten')"), std::string::npos);
  EXPECT_NE(refusal("1,8,10,5,,5,2.5,,0,0.1,nan,0.3,0.4").find("column 11 (best gene 2) is not a finite number ('nan')"),
            std::string::npos);
  EXPECT_NE(refusal("1,8,10,5,,5,2.5,,0,0.1,0.2,inf,0.4").find("column 12 (mean gene 1) is not a finite number"), std::string::npos);
  EXPECT_NE(refusal("1,8,10,5,,5,2.5,,0,0.1,0.2,,0.4").find("column 12 is not a number ('')"), std::string::npos);
}

// Re-seals a checkpoint's text after an edit (the seal is a hash of the rest).
std::string Reseal(std::string ck) {
  ck.erase(ck.rfind("seal "));
  return ck + "seal " + Hex64(Fnv1a(ck)) + "\n";
}

// Tests that a re-sealed checkpoint is still checked: a section size beyond the file,
// a next_generation that disagrees with its table, and optimiser states with sizes
// beyond the population are refused as ConfigError naming the checkpoint and the field,
// before anything is allocated for them.
TEST(EvolutionTest, ResealedCheckpointsAreChecked) {
  const WorldSpec w = testing::DefaultGridWorld();
  ThreadEvaluator ev(1);
  for (const std::string opt : {"ga", "cmaes"}) {
    const fs::path dir = Scratch("resealed-" + opt);
    EvolutionOptions o = Small(dir, opt);
    o.generations = 3;
    StopAfter stopper(2);
    EXPECT_THROW(RunEvolution(o, w, ev, &stopper), std::runtime_error);
    const std::string ck = ReadFile((dir / "checkpoint").string());
    const std::string csv = ReadFile((dir / "generations.csv").string());
    auto edited = [&](const std::string& from, const std::string& to) {
      std::string s = ck;
      const auto at = s.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      return Reseal(s.replace(at, from.size(), to));
    };
    // An edit of the optimiser's state, with the state section's size kept right.
    auto edited_state = [&](const std::string& from, const std::string& to) {
      const auto head = ck.rfind("\nstate ") + 1;
      const auto body = ck.find('\n', head) + 1;
      std::string state = ck.substr(body, std::stoul(ck.substr(head + 6)));
      const auto at = state.find(from);
      EXPECT_NE(at, std::string::npos) << from;
      state.replace(at, from.size(), to);
      return Reseal(ck.substr(0, head) + "state " + std::to_string(state.size()) + "\n" + state + "\n" +
                    ck.substr(ck.rfind("seal ")));
    };
    const std::string csv_size = "csv " + std::to_string(csv.size()) + "\n";
    std::vector<std::pair<std::string, std::string>> cases = {
        {edited(csv_size, "csv 99999999999999\n"), "csv"},
        {edited("next_generation 2\n", "next_generation 1\n"), "next_generation"},
        {edited("next_generation 2\n", "next_generation 3\n"), "next_generation"},
    };
    if (opt == "ga") {
      cases.push_back({edited_state("population 10 ", "population 1000000000000 "), "state"});
    } else {
      cases.push_back({edited_state("\nevaluated 10\n", "\nevaluated 100000000000\n"), "state"});
      cases.push_back({edited_state("algorithm ", "algorithm 9999999999"), "state"});
    }
    o.resume = true;
    for (const auto& [text, field] : cases) {
      WriteFileAtomic((dir / "checkpoint").string(), text);
      try {
        RunEvolution(o, w, ev);
        ADD_FAILURE() << opt << " " << field << ": accepted";
      } catch (const ConfigError& e) {
        EXPECT_EQ(e.location(), (dir / "checkpoint").string());
        EXPECT_EQ(e.field(), field) << e.what();
      }
      EXPECT_EQ(ReadFile((dir / "generations.csv").string()), csv);
    }
  }
}

// Tests that a run stopped after any generation and resumed writes the same
// generations.csv, best.yaml and mean.yaml as an uninterrupted run.
TEST(EvolutionTest, ResumeAfterEachGenerationIsIdentical) {
  const WorldSpec w = testing::DefaultGridWorld();
  ThreadEvaluator ev(2);
  for (const std::string opt : {"ga", "cmaes"}) {
    const fs::path whole = Scratch("whole-" + opt);
    RunEvolution(Small(whole, opt), w, ev);
    for (int stop = 1; stop < 6; ++stop) {
      const fs::path dir = Scratch("resume-" + opt + std::to_string(stop));
      StopAfter stopper(stop);
      EXPECT_THROW(RunEvolution(Small(dir, opt), w, ev, &stopper), std::runtime_error);
      EvolutionOptions again = Small(dir, opt);
      again.resume = true;
      RunEvolution(again, w, ev);
      for (const char* f : {"generations.csv", "best.yaml", "mean.yaml"}) {
        EXPECT_EQ(ReadFile((dir / f).string()), ReadFile((whole / f).string())) << opt << " stop " << stop << " " << f;
      }
    }
  }
}

// Tests that a run killed after its final checkpoint but before its genome files
// were written recovers them on --resume (simulated by deleting them).
TEST(EvolutionTest, CompleteRunRebuildsItsFiles) {
  const WorldSpec w = testing::DefaultGridWorld();
  const fs::path dir = Scratch("rebuild");
  ThreadEvaluator ev(1);
  EvolutionOptions o = Small(dir);
  o.generations = 2;
  RunEvolution(o, w, ev);
  const std::string best = ReadFile((dir / "best.yaml").string()), mean = ReadFile((dir / "mean.yaml").string());
  fs::remove(dir / "best.yaml");
  WriteFileAtomic((dir / "mean.yaml").string(), "stale");
  o.resume = true;
  EXPECT_EQ(RunEvolution(o, w, ev).generation, 0);
  EXPECT_EQ(ReadFile((dir / "best.yaml").string()), best);
  EXPECT_EQ(ReadFile((dir / "mean.yaml").string()), mean);
}

// Tests that the GA learns on the error-free paper world: the mean fitness of
// the last generations is well above the random first generation's.
TEST(EvolutionTest, GaLearns) {
  const WorldSpec w = testing::DefaultGridWorld();
  const fs::path dir = Scratch("learns");
  ThreadEvaluator ev(2);
  EvolutionOptions o = Small(dir);
  o.generations = 15;
  o.settings.population = 30;
  RunEvolution(o, w, ev);
  const std::string csv = ReadFile((dir / "generations.csv").string());
  std::vector<double> means;
  std::istringstream is(csv);
  std::string line;
  std::getline(is, line);
  while (std::getline(is, line)) {
    std::istringstream ls(line);
    std::string cell;
    for (int k = 0; k < 4; ++k) std::getline(ls, cell, ',');
    means.push_back(std::stod(cell));
  }
  ASSERT_EQ(means.size(), 15u);
  EXPECT_GT((means[12] + means[13] + means[14]) / 3, 2.0 * means[0]);
}

// Tests that the GA evolves a controller other than the CPFA (the baseline's two parameters).
TEST(EvolutionTest, EvolvesAnyController) {
  const WorldSpec w = testing::DefaultGridWorld({"robots.controller=formica.random_walk"});
  const fs::path dir = Scratch("random-walk");
  ThreadEvaluator ev(2);
  const GenerationRecord r = RunEvolution(Small(dir), w, ev);
  EXPECT_EQ(r.best_genome.values.size(), 2u);
  EXPECT_NE(ReadFile((dir / "best.yaml").string()).find("turn_sigma"), std::string::npos);
}


// Records what a batch reports of its progress.
class RecordedProgress final : public BatchProgress {
 public:
  void Started(std::size_t tasks) override {
    std::lock_guard<std::mutex> lock(mutex);
    latest.assign(tasks, 0.0);
    finished.assign(tasks, 0);
  }
  void Advanced(std::size_t task, double simulated_s) override {
    std::lock_guard<std::mutex> lock(mutex);
    if (simulated_s <= latest[task]) backwards = true;
    latest[task] = simulated_s;
    ++reports;
  }
  void Finished(std::size_t task) override {
    std::lock_guard<std::mutex> lock(mutex);
    ++finished[task];
  }
  std::mutex mutex;
  std::vector<double> latest;
  std::vector<int> finished;
  int reports = 0;
  bool backwards = false;
};

// Tests that a long (physics) evaluation tells its batch how far it has got every
// 10 simulated seconds up to its end, that every task is reported finished once,
// and that watching changes no result (issue 14, defect 16).
TEST(BatchProgress, PhysicsEvaluationsReportHowFarTheyHaveGot) {
  const WorldSpec world = LoadWorldFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/paper-physics.yaml",
                                        {ConfigOverride::Parse("evaluation.duration_s=30")}, testing::TestRegistry());
  const Genome genome = LoadGenomeFile(std::string(FORMICA_SOURCE_DIR) + "/worlds/params/paper-evolved.yaml",
                                       world.controller->parameters(), world.controller_id);
  const std::vector<EvaluationTask> tasks = {{0, SeedsForReplicate(5, 0)}, {0, SeedsForReplicate(5, 1)}};
  ThreadEvaluator quiet(2);
  const std::vector<EvaluationResult> plain = quiet.EvaluateAll(world, {genome}, tasks);
  ThreadEvaluator watched(2);
  RecordedProgress progress;
  watched.set_progress(&progress);
  const std::vector<EvaluationResult> seen = watched.EvaluateAll(world, {genome}, tasks);
  for (std::size_t i = 0; i < tasks.size(); ++i) {
    EXPECT_EQ(seen[i].collected, plain[i].collected);
    ASSERT_EQ(seen[i].metrics.size(), plain[i].metrics.size());
    for (std::size_t k = 0; k < plain[i].metrics.size(); ++k) EXPECT_EQ(seen[i].metrics[k].value, plain[i].metrics[k].value);
    EXPECT_EQ(progress.finished[i], 1);
    EXPECT_NEAR(progress.latest[i], 30.0, 1e-6);  // the last report is at the end
  }
  EXPECT_EQ(progress.reports, 6);  // 10, 20 and 30 s for each of the two
  EXPECT_FALSE(progress.backwards);
}

}  // namespace
}  // namespace formica::ga
