#include "experiments/compare.h"

#include <cmath>
#include <stdexcept>

#include "core/engine.h"
#include "core/error.h"
#include "core/random.h"
#include "core/stats.h"

namespace formica::experiments {

Comparison Compare(const std::vector<WorldResults>& results) {
  Comparison c;
  if (results.empty()) return c;
  const std::size_t n = results.front().collected.size();
  for (const WorldResults& w : results) {
    if (w.collected.size() != n || w.ok.size() != n) throw std::invalid_argument("every world needs the same replicates");
    std::vector<double> ok_values;
    for (std::size_t i = 0; i < n; ++i) {
      if (w.ok[i]) ok_values.push_back(w.collected[i]);
    }
    const Summary s = Summarize(ok_values);
    c.worlds.push_back({w.world, s.n, static_cast<int>(n) - s.n, s.mean, s.sd, std::isfinite(s.ci95) ? s.ci95 : 0.0});
  }
  const WorldResults& ref = results.front();
  for (std::size_t k = 1; k < results.size(); ++k) {
    const WorldResults& w = results[k];
    std::vector<double> a, b, d;
    for (std::size_t i = 0; i < n; ++i) {
      if (!w.ok[i] || !ref.ok[i]) continue;
      a.push_back(w.collected[i]);
      b.push_back(ref.collected[i]);
      d.push_back(w.collected[i] - ref.collected[i]);
    }
    PairedDifference p;
    p.world = w.world;
    p.reference = ref.world;
    const Summary s = Summarize(d);
    p.n = s.n;
    p.mean = s.mean;
    p.sd = s.sd;
    p.ci95 = std::isfinite(s.ci95) ? s.ci95 : 0.0;
    double sa = 0, sb = 0;
    for (std::size_t i = 0; i < a.size(); ++i) sa += a[i], sb += b[i];
    p.gap = sb > 0 ? sa / sb - 1 : 0.0;
    if (a.size() >= 2) {
      const TTest t = PairedTTest(a, b);
      p.t = t.t;
      p.dof = t.dof;
      p.p = t.p;
    }
    c.paired.push_back(p);
  }
  return c;
}

void CheckPaired(const std::vector<const WorldSpec*>& worlds, std::uint64_t seed, int replicates) {
  if (worlds.size() < 2) return;
  const WorldSpec& ref = *worlds.front();
  for (std::size_t k = 1; k < worlds.size(); ++k) {
    const WorldSpec& w = *worlds[k];
    auto fail = [&](const std::string& what) {
      throw ConfigError(w.file, "", "cannot be paired with " + ref.file + ": " + what);
    };
    if (w.arena.cells != ref.arena.cells || w.arena.size_m != ref.arena.size_m) fail("the arenas differ");
    if (w.arena.nest.x != ref.arena.nest.x || w.arena.nest.y != ref.arena.nest.y) fail("the nest cells differ");
    for (int r = 0; r < replicates; ++r) {
      const std::uint64_t layout_seed = SeedsForReplicate(seed, static_cast<std::uint64_t>(r)).layout;
      Rng ra(layout_seed), rb(layout_seed);
      const Layout la = DrawLayout(ref, ra), lb = DrawLayout(w, rb);
      bool same = la.resources.size() == lb.resources.size();
      for (std::size_t i = 0; same && i < la.resources.size(); ++i) {
        same = la.resources[i].x == lb.resources[i].x && la.resources[i].y == lb.resources[i].y;
      }
      if (!same) fail("replicate " + std::to_string(r) + " draws different resource cells (layout settings differ)");
    }
  }
}

}  // namespace formica::experiments
