// The grid's outcome distributions and its whole-process speed (issue 16).
//
//   build/bin/grid_distributions [--seed S] [evaluations]      (default seed 2013, 10000)
//     For each of the five reference conditions (no error; positional sigma 2 and
//     5.625 cells; detection miss rate 0.4 and 0.8), the evolved genome
//     (worlds/params/paper-evolved.yaml) on worlds/paper-grid.yaml: the mean
//     resources collected over `evaluations` evaluations (replicates 0.. of seed
//     S) with its standard error, and the mean pickups. Run it on two builds
//     to compare a change of the random generator: each mean should lie within
//     one combined standard error, sqrt(se_a^2 + se_b^2), of the other's.
//
//   build/bin/grid_distributions --time [evaluations]   (default 2000)
//     Runs that many error-free evaluations on one thread and prints the
//     process's CPU time per evaluation (set-up included: the whole process).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <string>
#include <vector>

#include "app/builtins.h"
#include "core/engine.h"
#include "core/world_spec.h"

namespace {
using namespace formica;

struct Condition {
  const char* name;
  const char* set;  // one --set override, or nullptr
};

const Condition kConditions[] = {
    {"no error", nullptr},
    {"sigma 2 cells", "errors.positional_sigma_cells=2"},
    {"sigma 5.625 cells", "errors.positional_sigma_cells=5.625"},
    {"detection miss 0.4", "errors.detection_miss_rate=0.4"},
    {"detection miss 0.8", "errors.detection_miss_rate=0.8"},
};

WorldSpec World(const Registry& registry, const char* set) {
  std::vector<ConfigOverride> o;
  if (set) o.push_back(ConfigOverride::Parse(set));
  return LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml", o, registry);
}

Genome Evolved(const WorldSpec& world) {
  return LoadGenomeFile(FORMICA_SOURCE_DIR "/worlds/params/paper-evolved.yaml",
                        world.controller->parameters(), world.controller_id);
}

double CpuSeconds() { return static_cast<double>(std::clock()) / CLOCKS_PER_SEC; }
}  // namespace

int main(int argc, char** argv) {
  std::uint64_t seed = 2013;
  if (argc > 2 && std::strcmp(argv[1], "--seed") == 0) {
    char* end = nullptr;
    seed = std::strtoull(argv[2], &end, 10);
    if (end == argv[2] || *end != '\0') {
      std::fprintf(stderr, "grid_distributions: --seed wants a whole number, not '%s'\n", argv[2]);
      return 2;
    }
    argv += 2;
    argc -= 2;
  }
  const bool time_only = argc > 1 && std::strcmp(argv[1], "--time") == 0;
  const int arg = time_only ? 2 : 1;
  long n = time_only ? 2000 : 10000;
  if (argc > arg) {
    char* end = nullptr;
    n = std::strtol(argv[arg], &end, 10);
    if (end == argv[arg] || *end != '\0' || n <= 0 || argc > arg + 1) {
      std::fprintf(stderr, "usage: grid_distributions [--seed S] [evaluations]\n"
                           "       grid_distributions --time [evaluations]\n");
      return 2;
    }
  }
  const Registry registry = BuiltinRegistry();
  if (time_only) {
    const WorldSpec world = World(registry, nullptr);
    const Genome genome = Evolved(world);
    long collected = 0;
    for (long i = 0; i < n; ++i) {
      collected += Evaluate(world, genome, SeedsForReplicate(7, static_cast<std::uint64_t>(i))).collected;
    }
    const double cpu = CpuSeconds();  // the whole process: start-up and set-up included
    std::printf("%ld evaluations on one thread: %.3f s CPU, %.4f ms per evaluation; mean collected %.2f\n",
                n, cpu, 1e3 * cpu / static_cast<double>(n),
                static_cast<double>(collected) / static_cast<double>(n));
    return 0;
  }
  std::printf("%-20s %10s %12s %8s %12s\n", "condition", "n", "mean", "se", "pickups");
  for (const Condition& c : kConditions) {
    const WorldSpec world = World(registry, c.set);
    const Genome genome = Evolved(world);
    double sum = 0, sum2 = 0, pickups = 0;
    for (long i = 0; i < n; ++i) {
      const EvaluationResult r = Evaluate(world, genome, SeedsForReplicate(seed, static_cast<std::uint64_t>(i)));
      sum += r.collected;
      sum2 += static_cast<double>(r.collected) * r.collected;
      pickups += r.metric("pickups");
    }
    const double nd = static_cast<double>(n);
    const double mean = sum / nd;
    const double var = (sum2 - nd * mean * mean) / (nd - 1);
    std::printf("%-20s %10ld %12.3f %8.3f %12.3f\n", c.name, n, mean, std::sqrt(var / nd), pickups / nd);
  }
  return 0;
}
