// The grid's outcome distributions and its whole-process speed (issue 16).
//
//   build/bin/grid_distributions [--seed S] [evaluations]      (default 10000 per seed)
//     For each of the five reference conditions (no error; positional sigma 2 and
//     5.625 cells; detection miss rate 0.4 and 0.8), the evolved genome
//     (worlds/params/paper-evolved.yaml) on worlds/paper-grid.yaml: the mean
//     resources collected over `evaluations` evaluations (replicates 0.. of each
//     seed; seeds 2013, 7, 8 and 9 pooled unless --seed names one) with its standard
//     error and the mean pickups; beside them the same means as the PCG64 generator
//     gave them (formica at 869488f, before SplitMix64), where recorded (10000
//     evaluations per seed), and the difference in combined standard errors,
//     (mean - reference) / sqrt(se^2 + se_reference^2).
//
//   build/bin/grid_distributions --time [evaluations]   (default 2000)
//     Runs that many error-free evaluations on one thread and prints the
//     process's CPU time per evaluation (set-up included: the whole process).
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <ctime>
#include <iterator>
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

// PCG64's means and standard errors (grid_distributions --seed S at 869488f, 10000
// evaluations), per seed, in kConditions' order.
struct Reference {
  std::uint64_t seed;
  double mean[5], se[5];
};
const Reference kPcg64[] = {
    {2013, {166.147, 153.380, 118.345, 137.978, 73.746}, {0.127, 0.142, 0.116, 0.125, 0.116}},
    {7, {165.760, 153.113, 118.186, 137.831, 73.579}, {0.127, 0.142, 0.113, 0.124, 0.117}},
    {8, {165.762, 153.537, 118.466, 137.948, 73.686}, {0.130, 0.142, 0.115, 0.124, 0.117}},
    {9, {165.637, 153.278, 118.236, 137.739, 73.502}, {0.130, 0.142, 0.116, 0.124, 0.116}},
};
constexpr long kReferenceEvaluations = 10000;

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
  std::vector<std::uint64_t> seeds = {2013, 7, 8, 9};
  if (argc > 2 && std::strcmp(argv[1], "--seed") == 0) {
    char* end = nullptr;
    seeds = {std::strtoull(argv[2], &end, 10)};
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
  // The reference for these seeds: every seed recorded, at the recorded count.
  std::vector<const Reference*> refs;
  for (std::uint64_t s : seeds) {
    for (const Reference& r : kPcg64) {
      if (r.seed == s && n == kReferenceEvaluations) refs.push_back(&r);
    }
  }
  const bool have_ref = refs.size() == seeds.size();
  std::printf("seeds");
  for (std::uint64_t s : seeds) std::printf(" %llu", static_cast<unsigned long long>(s));
  std::printf(", %ld evaluations each%s\n", n, have_ref ? "; reference: PCG64 at 869488f" : "; no reference recorded");
  std::printf("%-20s %8s %10s %7s %10s %10s %7s %8s\n", "condition", "n", "mean", "se", "pickups", "PCG64", "se",
              "diff/se");
  for (std::size_t c = 0; c < std::size(kConditions); ++c) {
    const WorldSpec world = World(registry, kConditions[c].set);
    const Genome genome = Evolved(world);
    double sum = 0, sum2 = 0, pickups = 0;
    for (std::uint64_t s : seeds) {
      for (long i = 0; i < n; ++i) {
        const EvaluationResult r = Evaluate(world, genome, SeedsForReplicate(s, static_cast<std::uint64_t>(i)));
        sum += r.collected;
        sum2 += static_cast<double>(r.collected) * r.collected;
        pickups += r.metric("pickups");
      }
    }
    const double nd = static_cast<double>(n) * static_cast<double>(seeds.size());
    const double mean = sum / nd;
    const double var = (sum2 - nd * mean * mean) / (nd - 1);
    const double se = std::sqrt(var / nd);
    std::printf("%-20s %8.0f %10.3f %7.3f %10.3f", kConditions[c].name, nd, mean, se, pickups / nd);
    if (have_ref) {
      // Equal counts per seed: the pooled mean is the seeds' mean, its variance theirs over k^2.
      double ref_mean = 0, ref_var = 0;
      for (const Reference* r : refs) {
        ref_mean += r->mean[c];
        ref_var += r->se[c] * r->se[c];
      }
      const double k = static_cast<double>(refs.size());
      ref_mean /= k;
      const double ref_se = std::sqrt(ref_var) / k;
      std::printf(" %10.3f %7.3f %+8.2f", ref_mean, ref_se, (mean - ref_mean) / std::sqrt(se * se + ref_se * ref_se));
    }
    std::printf("\n");
  }
  return 0;
}
