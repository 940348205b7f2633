#pragma once
/// @file
/// Shared geometry and the unit conversions stated once: the arena's cell
/// lattice (cells <-> metres) and the genome's time unit (ticks <-> seconds).
///
/// World frame W: origin at the arena's centre, x east, y north, metres.
/// Cell (i, j) covers [i, i+1) x [j, j+1) cell lengths from the arena's south-west
/// corner; its centre is the cell's position in W.

#include <cmath>
#include <cstdint>

#include <Eigen/Core>

namespace formica {

/// A 2-D vector in metres (or a direction).
using Vec2 = Eigen::Vector2d;

/// One tick of the study's model in seconds: 1800 s / 6750 ticks. The genome's
/// rates are per tick, per travel or search step and per turn (docs/model.md §6).
inline constexpr double kTickSeconds = 1800.0 / 6750.0;

/// Converts a duration in ticks to seconds.
constexpr double TicksToSeconds(double ticks) { return ticks * kTickSeconds; }
/// Converts a duration in seconds to ticks (not rounded).
constexpr double SecondsToTicks(double seconds) { return seconds / kTickSeconds; }

/// Integer cell coordinates on the arena lattice.
struct Cell {
  int x = 0;
  int y = 0;
  friend bool operator==(const Cell&, const Cell&) = default;
};

/// Rounds half away from zero, as std::lround does, without a library call
/// (|x| < 2^52).
inline long RoundHalfAway(double x) {
  const long i = static_cast<long>(x);  // truncates toward zero
  const double f = x - static_cast<double>(i);  // exact
  return i + static_cast<long>(f >= 0.5) - static_cast<long>(f <= -0.5);  // branch-free
}

/// std::lround(x) for any x: RoundHalfAway where it is exact, the library call for
/// the rest (huge, infinite or NaN).
inline long RoundHalfAwayAny(double x) { return std::fabs(x) < 0x1.0p52 ? RoundHalfAway(x) : std::lround(x); }

/// The arena's lattice: `cells` per side over `size_m` metres.
struct ArenaGeometry {
  int cells = 90;
  double size_m = 10.0;
  Cell nest{45, 45};

  /// Length of one cell (one travel or search step) in metres.
  double cell_m() const { return size_m / cells; }

  /// True if the cell lies on the lattice.
  bool InGrid(Cell c) const { return c.x >= 0 && c.y >= 0 && c.x < cells && c.y < cells; }

  /// Centre of a cell in the world frame, metres.
  Vec2 CellToWorld(Cell c) const {
    const double h = 0.5 * size_m;
    return Vec2((c.x + 0.5) * cell_m() - h, (c.y + 0.5) * cell_m() - h);
  }

  /// The cell containing a world point, clipped onto the lattice (clipped before it is
  /// rounded, so a far point, however far, lands on the nearest edge; NaN on cell 0).
  Cell WorldToCell(const Vec2& p_W) const {
    const double h = 0.5 * size_m;
    auto clip = [this](double v) {
      if (!(v > 0)) return 0;
      if (v >= cells - 1) return cells - 1;
      return static_cast<int>(RoundHalfAway(v));
    };
    return Cell{clip((p_W.x() + h) / cell_m() - 0.5), clip((p_W.y() + h) / cell_m() - 0.5)};
  }
};

}  // namespace formica
