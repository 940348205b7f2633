// The study-size evolution (100 teams x 100 generations x 8 evaluations =
// 80,000 grid evaluations) timed on 1 thread and on all cores, with the
// parallel speed-up. Issue 16's target: under 20 s of wall time on 2 cores.
//
//   build/bin/evolve_bench [generations] [population] [evaluations]
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <filesystem>
#include <string>

#include "app/builtins.h"
#include "core/parallel.h"
#include "ga/evolution.h"

int main(int argc, char** argv) {
  using namespace formica;
  const int generations = argc > 1 ? std::atoi(argv[1]) : 100;
  const int population = argc > 2 ? std::atoi(argv[2]) : 100;
  const int evaluations = argc > 3 ? std::atoi(argv[3]) : 8;
  const Registry registry = BuiltinRegistry();
  const WorldSpec world = LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml", {}, registry);
  const int cores = HardwareThreads();
  double one = 0;
  for (int threads : {1, cores}) {
    const std::string dir = (std::filesystem::temp_directory_path() / ("formica-evolve-bench-" + std::to_string(threads))).string();
    std::filesystem::remove_all(dir);
    ga::EvolutionOptions o;
    o.world_file = "worlds/paper-grid.yaml";
    o.generations = generations;
    o.evaluations = evaluations;
    o.settings.population = population;
    o.out_dir = dir;
    ga::ThreadEvaluator ev(threads);
    const auto t0 = std::chrono::steady_clock::now();
    const ga::GenerationRecord last = ga::RunEvolution(o, world, ev);
    const double s = std::chrono::duration<double>(std::chrono::steady_clock::now() - t0).count();
    if (threads == 1) one = s;
    const long evals = static_cast<long>(generations) * population * evaluations;
    std::printf("threads %d: %ld evaluations in %.2f s (%.0f evaluations/s, %.3f ms CPU-thread per evaluation); "
                "final mean %.2f per evaluation\n",
                threads, evals, s, evals / s, 1e3 * s * threads / evals, last.mean / evaluations);
    if (threads != 1) std::printf("speed-up 1 -> %d threads: %.2fx\n", threads, one / s);
    std::filesystem::remove_all(dir);
    if (cores == 1) break;
  }
  return 0;
}
