// Grid evaluation speed: one evaluation (6 robots, 6750 ticks, power-law layout)
// on one core, and evaluations per second on all cores.
//
//   build/bin/grid_bench --benchmark_repetitions=10 --benchmark_report_aggregates_only=true
//
// Issue 16's target: <= 0.32 ms per evaluation on one core, as a whole process
// (bench/grid_distributions --time); the authors' original simulator needs about
// 3.2 ms on this machine.
#include <benchmark/benchmark.h>

#include "app/builtins.h"
#include "core/engine.h"
#include "core/parallel.h"
#include "core/world_spec.h"

namespace {
using namespace formica;

struct Fixture {
  Registry registry = BuiltinRegistry();
  WorldSpec world = LoadWorldFile(FORMICA_SOURCE_DIR "/worlds/paper-grid.yaml", {}, registry);
  // The evolved genome (worlds/params/paper-evolved.yaml) is what a GA run
  // spends its time on; the hand-picked example decays pheromones slowly, so
  // its nest logic weighs far more.
  Genome evolved = LoadGenomeFile(FORMICA_SOURCE_DIR "/worlds/params/paper-evolved.yaml",
                                  world.controller->parameters(), world.controller_id);
  Genome example = LoadGenomeFile(FORMICA_SOURCE_DIR "/worlds/params/example.yaml",
                                  world.controller->parameters(), world.controller_id);
  const Genome& genome(int which) const { return which == 0 ? evolved : example; }
};

Fixture& F() {
  static Fixture f;
  return f;
}

// One evaluation on one core; a fresh layout and seed each iteration.
// Argument 0: the evolved genome; 1: the hand-picked example.
void BM_GridEvaluation(benchmark::State& state) {
  Fixture& f = F();
  const Genome& genome = f.genome(static_cast<int>(state.range(0)));
  std::uint64_t i = 0;
  long collected = 0;
  for (auto _ : state) {
    const EvaluationResult r = Evaluate(f.world, genome, SeedsForReplicate(7, i++));
    collected += r.collected;
    benchmark::DoNotOptimize(r.collected);
  }
  state.counters["collected_per_eval"] = static_cast<double>(collected) / static_cast<double>(i);
}
BENCHMARK(BM_GridEvaluation)->Arg(0)->Arg(1)->Unit(benchmark::kMicrosecond);

// A batch of evaluations on every core (ParallelFor), reported as evaluations per second.
void BM_GridBatchAllCores(benchmark::State& state) {
  Fixture& f = F();
  const std::size_t batch = 800;
  std::uint64_t base = 0;
  for (auto _ : state) {
    std::vector<int> out(batch);
    ParallelFor(batch, 0, [&](std::size_t k, int) {
      out[k] = Evaluate(f.world, f.evolved, SeedsForReplicate(11, base + k)).collected;
    });
    base += batch;
    benchmark::DoNotOptimize(out.data());
  }
  state.counters["threads"] = HardwareThreads();
  state.counters["evals_per_s"] = benchmark::Counter(
      static_cast<double>(base), benchmark::Counter::kIsRate);
  state.SetItemsProcessed(static_cast<std::int64_t>(base));
}
BENCHMARK(BM_GridBatchAllCores)->Unit(benchmark::kMillisecond)->UseRealTime();
}  // namespace

BENCHMARK_MAIN();
