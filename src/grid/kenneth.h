#pragma once
/// @file
/// The Kenneth travel move of the grid (docs/model.md §2): one step to a neighbouring
/// cell that is closer to the target, chosen with chance proportional to how much
/// closer it is; its weights, their integer form, and the prepared table.

#include <cstdint>
#include <vector>

#include "core/geometry.h"
#include "core/random.h"

namespace formica::grid {

/// Running sums of the Kenneth weights for an offset (ax, ay) >= 0 to the target,
/// not adjacent, over the five neighbours that can be closer: (1,0), (0,1),
/// (1,1), (1,-1), (-1,1). A neighbour s is closer iff 2 (a.s) > |s|^2 (exact in
/// integers) and then weighs |a| - |a - s|; the others weigh 0.
void KennethWeights(int ax, int ay, double cum[5]);

/// A Kenneth move toward an offset (dx, dy) with |dx|, |dy| = (ax, ay), not
/// adjacent, in integers: the move for r = Rng::Next() >> 11 (the 53 bits
/// Rng::Uniform uses) is field number #{l : r >= threshold[l]} of the offset's
/// quadrant. The same move as KennethWeights' running sums give for
/// u = Uniform() * total (the neighbour whose interval holds u, the last one if
/// rounding puts u at the total), without the floating-point steps.
struct alignas(32) KennethEntry {
  std::uint64_t threshold[3];  ///< unused ones never reached (2^64 - 1)
  /// 16 bits per quadrant q = (dx < 0) + 2 (dy < 0), 4 per field l: the move's
  /// x + 1, then (y + 1) << 2, signs applied.
  std::uint64_t moves = 0;
};
/// The integer form of KennethWeights(ax, ay).
KennethEntry MakeKennethEntry(int ax, int ay);
/// The quadrant of an offset (KennethEntry::moves).
inline unsigned KennethQuadrant(int dx, int dy) {
  return static_cast<unsigned>(dx < 0) | (static_cast<unsigned>(dy < 0) << 1);
}
/// The move (x, y) an entry gives in quadrant q for the 53 random bits r.
inline Cell KennethEntryMove(const KennethEntry& e, unsigned q, std::uint64_t r) {
  const unsigned l = static_cast<unsigned>(r >= e.threshold[0]) + static_cast<unsigned>(r >= e.threshold[1]) +
                     static_cast<unsigned>(r >= e.threshold[2]);
  const auto m = static_cast<unsigned>(e.moves >> (16 * q + 4 * l));
  return Cell{static_cast<int>(m & 3u) - 1, static_cast<int>((m >> 2) & 3u) - 1};
}

/// The integer moves of every offset of a lattice up to kMaxCells a side (empty above:
/// those lattices compute each move).
struct KennethTable {
  static constexpr int kMaxCells = 256;  // 2 MB
  int cells = 0;                      ///< of the table; 0 without one
  int shift = 0;                      ///< a row is 2^shift >= cells entries (a shift, not a multiply)
  std::vector<KennethEntry> entries;  ///< index (ax << shift) + ay
  /// The table for a lattice of `cells` a side.
  static KennethTable For(int cells);
};

/// A Kenneth move computed from the weights, toward an offset (dx, dy), not adjacent:
/// on the lattice's border (where some neighbours are off it), or without a table
/// entry for the offset. Out of line: rare where there is a table.
void KennethMoveComputed(Cell& pos, int dx, int dy, const ArenaGeometry& arena, Rng& rng);

/// One Kenneth move of `pos` toward `target`: onto it if adjacent, else one draw of
/// `rng` picks the move, from `table` where it holds the offset, computed otherwise.
/// Inline: it is the travel and return loops' step.
inline void KennethMove(Cell& pos, Cell target, const ArenaGeometry& arena, Rng& rng, const KennethTable* table) {
  const int dx = target.x - pos.x;
  const int dy = target.y - pos.y;
  if (dx == 0 && dy == 0) return;
  if (static_cast<unsigned>(dx + 1) <= 2u && static_cast<unsigned>(dy + 1) <= 2u) {
    pos = target;  // an in-grid 8-neighbour: step onto it
    return;
  }
  const unsigned inner = static_cast<unsigned>(arena.cells - 2);
  const int ax = dx < 0 ? -dx : dx, ay = dy < 0 ? -dy : dy;
  if (table == nullptr || ax >= table->cells || ay >= table->cells ||
      static_cast<unsigned>(pos.x - 1) >= inner || static_cast<unsigned>(pos.y - 1) >= inner) {
    KennethMoveComputed(pos, dx, dy, arena, rng);
    return;
  }
  const KennethEntry& e = table->entries[(static_cast<std::size_t>(ax) << table->shift) + static_cast<std::size_t>(ay)];
  const Cell m = KennethEntryMove(e, KennethQuadrant(dx, dy), rng.Next() >> 11);
  pos.x += m.x;
  pos.y += m.y;
}

}  // namespace formica::grid
