#pragma once
/// @file
/// Resource layouts of docs/model.md §2: singles and piles placed one resource at a time.

#include <memory>
#include <string>
#include <vector>

#include "core/plugin.h"

namespace formica::foraging {

/// `count` piles of `size` resources each.
struct PileGroup {
  int count = 0;
  int size = 0;
};

/// Singles first, each at a uniform random cell of the whole lattice (the nest
/// included), redrawn while occupied; then each pile group in order. A pile's
/// centre is an integer in [2, cells-5] per axis, redrawn while it lies closer
/// than 2 cells to an earlier centre. Each resource of a pile is placed on its
/// own: R = 2; draw r ~ U[0, R), a ~ U[0, 2π); cell = round(centre + r (cos a, sin a)),
/// each coordinate clipped onto the lattice; if occupied, R += 1 and draw again.
class PilesLayout final : public LayoutGenerator {
 public:
  PilesLayout(int singles, std::vector<PileGroup> piles);
  Layout Generate(const ArenaGeometry& arena, Rng& rng) const override;
  int resource_count() const override;
  /// Too many resources (more than half the lattice's cells), piles on a lattice
  /// with no room for their centres ([2, cells-5] per axis), or more piles than can
  /// be kept 2 cells apart there with room to spare (each centre rules out at most
  /// 9 cells; at most half the room may be ruled out).
  std::string Misfit(const ArenaGeometry& arena) const override;
  int singles() const { return singles_; }
  const std::vector<PileGroup>& piles() const { return piles_; }

 private:
  int singles_;
  std::vector<PileGroup> piles_;
};

/// The cell round(centre + r (cos a, sin a)) per axis, rounding half away from zero
/// and unclipped, with libm's std::cos and std::sin: the same integers, but cos and sin
/// come from a short polynomial wherever its error (below 1e-13) cannot move a
/// coordinate across a rounding boundary, and from libm where it could (about one call
/// in 10^8) or where the angle lies outside [-2^20, 2^20]. Half of PilesLayout's cost
/// was libm's sincos.
Cell PolarCell(Cell centre, double r, double a);

/// Most resources a layout may hold (half the largest lattice's cells).
inline constexpr long long kMaxResources = 50000000;

/// A layout type with preset counts ("power_law", "clustered", "random"); the
/// `singles` and `piles` keys override the preset.
class PilesLayoutPlugin final : public LayoutPlugin {
 public:
  PilesLayoutPlugin(std::string id, std::string description, int singles,
                    std::vector<PileGroup> piles);
  std::string id() const override { return id_; }
  std::string description() const override { return description_; }
  std::vector<KeyDoc> keys() const override;
  std::shared_ptr<const LayoutGenerator> Configure(const ConfigNode& layout) const override;

 private:
  std::string id_, description_;
  int singles_;
  std::vector<PileGroup> piles_;
};

/// The study's power-law layout: 64 singles, 16 piles of 4, 4 of 16, 1 of 64 (256 in all).
PilesLayout PowerLawLayout();

}  // namespace formica::foraging
