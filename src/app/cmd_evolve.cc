#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <iostream>

#include <nlohmann/json.hpp>

#include "app/commands.h"
#include "app/manifest.h"
#include "app/output.h"
#include "core/io.h"
#include "ga/evolution.h"

namespace formica::app {

namespace {

// One progress line on a terminal, rewritten in place; nothing when not a terminal.
class Progress final : public ga::EvolutionObserver {
 public:
  explicit Progress(int evaluations) : evaluations_(evaluations), on_(::isatty(STDERR_FILENO) != 0) {}
  void OnGeneration(const ga::GenerationRecord& r, int generations, double rate, double left) override {
    if (!on_) return;
    std::fprintf(stderr, "\rgeneration %d/%d  best %.1f  mean %.1f (per evaluation)  %.0f evaluations/s  %dm%02ds left  ",
                 r.generation, generations, r.best / evaluations_, r.mean / evaluations_, rate,
                 static_cast<int>(left) / 60, static_cast<int>(left) % 60);
    if (r.generation == generations) std::fprintf(stderr, "\n");
    std::fflush(stderr);
  }

 private:
  int evaluations_;
  bool on_;
};

}  // namespace

void AddEvolveOptions(CLI::App& app, EvolveOptions& o) {
  app.add_option("--world", o.world, "world file (YAML)")->required();
  app.add_option("--population", o.population, "teams per generation")->check(CLI::Range(2, 1000000));
  app.add_option("--generations", o.generations, "generations")->check(CLI::Range(1, 1000000));
  app.add_option("--evaluations", o.evaluations, "layouts per team per generation")->check(CLI::Range(1, 100000));
  app.add_option("--optimizer", o.optimizer, "ga (the study's) or cmaes")->check(CLI::IsMember({"ga", "cmaes"}));
  AddSeedOption(app, o.seed, "master seed");
  AddParallelOptions(app, o.threads, o.mpi);
  app.add_option("--set", o.sets, "override a world key, e.g. errors.detection_miss_rate=0.4");
  app.add_option("--crossover-rate", o.crossover_rate, "GA: chance a gene comes from parent 2")->check(CLI::Range(0.0, 1.0));
  app.add_option("--mutation-rate", o.mutation_rate, "GA: chance a gene mutates")->check(CLI::Range(0.0, 1.0));
  app.add_option("--mutation-sd", o.mutation_sd, "GA: mutation sd relative to |v|")->check(CLI::Range(0.0, 100.0));
  app.add_option("--sigma0", o.sigma0, "CMA-ES: initial step, fraction of each gene's range")->check(CLI::Range(1e-6, 10.0));
  app.add_option("--initial", o.initial,
                 "GA: parameter files whose genomes take the first places of the first population "
                 "(at most --population; the rest drawn as usual), e.g. genomes evolved in a grid");
  app.add_option("--out", o.out, "output folder")->required();
  app.add_flag("--resume", o.resume, "continue the run whose checkpoint is in --out");
  AddFailureOption(app, o.max_failed);
  auto ga = [&o] { return o.optimizer == "ga"; };
  auto cmaes = [&o] { return o.optimizer == "cmaes"; };
  RefuseWhereInapplicable(app, {{"--sigma0", cmaes, "CMA-ES only (--optimizer cmaes); this run uses the GA"},
                                {"--crossover-rate", ga, "the GA only; this run uses CMA-ES"},
                                {"--mutation-rate", ga, "the GA only; this run uses CMA-ES"},
                                {"--mutation-sd", ga, "the GA only; this run uses CMA-ES"},
                                {"--initial", ga, "the GA only; this run uses CMA-ES"}});
}

EvolveOutcome Evolve(const EvolveOptions& o, const Registry& registry, const std::vector<std::string>& argv,
                     ga::BatchEvaluator* mpi, ga::EvolutionObserver* observer) {
  PrepareOut(o.out, OutKind::kFolder, "evolve");
  std::vector<ConfigOverride> overrides;
  for (const std::string& s : o.sets) overrides.push_back(ConfigOverride::Parse(s));
  const WorldSpec world = LoadWorldFile(o.world, overrides, registry);
  if (o.optimizer == "cmaes" && o.population < 5) {
    throw ConfigError("--population", "population", "CMA-ES needs at least 5 (got " + std::to_string(o.population) + ")");
  }

  if (world.controller->parameters().empty()) {
    throw ConfigError(world.file, "robots.controller", "controller '" + world.controller_id +
                                                           "' declares no evolvable parameters: nothing to evolve");
  }
  ga::EvolutionOptions eo;
  eo.world_file = o.world;
  eo.plugins = PluginIdentity(registry);
  eo.optimizer = o.optimizer;
  eo.generations = o.generations;
  eo.evaluations = o.evaluations;
  eo.settings.population = o.population;
  eo.settings.seed = o.seed;
  eo.settings.crossover_rate = o.crossover_rate;
  eo.settings.mutation_rate = o.mutation_rate;
  eo.settings.mutation_sd = o.mutation_sd;
  eo.settings.cmaes_sigma0 = o.sigma0;
  if (o.initial.size() > static_cast<std::size_t>(o.population)) {
    throw ConfigError("--initial", "initial",
                      std::to_string(o.initial.size()) + " parameter files for a population of " +
                          std::to_string(o.population));
  }
  for (const std::string& f : o.initial) {
    eo.settings.initial.push_back(
        LoadGenomeFile(f, world.controller->parameters(), world.controller_id, &registry, world.file));
  }
  eo.out_dir = o.out;
  eo.resume = o.resume;
  eo.failures.max_failed = o.max_failed;
  eo.warnings = &std::cerr;
  if (o.resume && !std::filesystem::exists(std::filesystem::path(o.out) / "checkpoint")) {
    std::cerr << "formica evolve: no checkpoint in " << o.out << "; starting a new run\n";
  }

  ga::ThreadEvaluator threads(o.threads);
  ga::BatchEvaluator& evaluator = Pick(threads, mpi);
  Progress progress(o.evaluations);
  const auto t0 = std::chrono::steady_clock::now();
  EvolveOutcome outcome;
  outcome.last = ga::RunEvolution(eo, world, evaluator, observer ? observer : &progress);
  const double wall_s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();

  nlohmann::json extra;
  extra["subcommand"] = "evolve";
  extra["optimizer"] = o.optimizer;
  extra["population"] = o.population;
  extra["generations"] = o.generations;
  extra["evaluations"] = o.evaluations;
  extra[mpi ? "mpi_ranks" : "threads"] = evaluator.parallelism();
  extra["overrides"] = o.sets;
  extra["resumed"] = o.resume;
  extra["wall_s_this_invocation"] = wall_s;
  std::vector<ManifestInput> inputs{{"world", o.world}};
  for (const std::string& f : o.initial) inputs.push_back({"initial", f});
  WriteFileAtomic(o.out + "/manifest.json", MakeManifest(argv, o.seed, inputs, extra).dump(2) + "\n");
  outcome.wall_s = wall_s;
  return outcome;
}

int RunEvolve(const EvolveOptions& o, const Registry& registry, const std::vector<std::string>& argv,
              ga::BatchEvaluator* mpi) {
  const EvolveOutcome outcome = Evolve(o, registry, argv, mpi);
  const ga::GenerationRecord& last = outcome.last;
  const double wall_s = outcome.wall_s;
  if (last.generation == 0) {
    Out() << "run in " << o.out << " was already complete\n";
  } else {
    Out() << "generation " << last.generation << ": best " << last.best / o.evaluations << ", mean "
              << last.mean / o.evaluations << " resources per evaluation (" << wall_s << " s)\n";
  }
  Out() << "results in " << o.out << ": generations.csv, best.yaml, mean.yaml, manifest.json\n";
  return 0;
}

}  // namespace formica::app
