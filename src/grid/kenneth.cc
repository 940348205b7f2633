#include "grid/kenneth.h"

#include <algorithm>
#include <cmath>
#include <cstdlib>

#include "core/error.h"

namespace formica::grid {

void KennethWeights(int ax, int ay, double cum[5]) {
  static constexpr int kCx[5] = {1, 0, 1, 1, -1};
  static constexpr int kCy[5] = {0, 1, 1, -1, 1};
  const bool closer[5] = {2 * ax > 1, 2 * ay > 1, ax + ay > 1, ax - ay > 1, ay - ax > 1};
  const double d0 = std::sqrt(static_cast<double>(ax * ax + ay * ay));
  double total = 0;
  for (int j = 0; j < 5; ++j) {
    const int ex = ax - kCx[j], ey = ay - kCy[j];
    if (closer[j]) total += d0 - std::sqrt(static_cast<double>(ex * ex + ey * ey));
    cum[j] = total;
  }
}

KennethEntry MakeKennethEntry(int ax, int ay) {
  static constexpr int kCx[5] = {1, 0, 1, 1, -1};
  static constexpr int kCy[5] = {0, 1, 1, -1, 1};
  double cum[5];
  KennethWeights(ax, ay, cum);
  const double total = cum[4];
  // u = U * total with U = r 2^-53 (exact), one rounding: monotone in r, so each
  // "u >= c" is "r >= the least r that gives it".
  constexpr std::uint64_t kSpan = std::uint64_t{1} << 53;
  const auto u = [&](std::uint64_t r) { return static_cast<double>(r) * 0x1.0p-53 * total; };
  const auto least = [&](double c) {
    if (!(u(kSpan - 1) >= c)) return ~std::uint64_t{0};
    const double guess = std::floor(c / total * 0x1.0p53);
    std::uint64_t r = guess <= 0 ? 0 : std::min(kSpan - 1, static_cast<std::uint64_t>(guess));
    while (r > 0 && u(r - 1) >= c) --r;
    while (u(r) < c) ++r;
    return r;
  };
  KennethEntry e;
  e.threshold[0] = e.threshold[1] = e.threshold[2] = ~std::uint64_t{0};
  // The neighbours of positive weight in order: the old rule picks the first j with
  // cum[j] > u, which is one of them, and the last one when u reaches the total.
  double before = 0;
  unsigned k = 0;
  for (int j = 0; j < 5; ++j) {
    if (!(cum[j] > before)) continue;
    FORMICA_THROW_UNLESS(k < 4, ax, ay);
    for (unsigned q = 0; q < 4; ++q) {
      const int x = (q & 1u) ? -kCx[j] : kCx[j], y = (q & 2u) ? -kCy[j] : kCy[j];
      e.moves |= static_cast<std::uint64_t>((x + 1) | ((y + 1) << 2)) << (16 * q + 4 * k);
    }
    if (k > 0) e.threshold[k - 1] = least(before);  // beyond the previous one: u >= its sum
    before = cum[j];
    ++k;
  }
  FORMICA_THROW_UNLESS(k > 0, ax, ay);
  return e;
}

namespace {
// The border case of a Kenneth move (rare): the in-grid neighbours that are
// closer, weighted by the reduction.
void KennethMoveOnBorder(Cell& pos, int dx, int dy, const ArenaGeometry& arena, Rng& rng);
}  // namespace

void KennethMoveComputed(Cell& pos, int dx, int dy, const ArenaGeometry& arena, Rng& rng) {
  const unsigned inner = static_cast<unsigned>(arena.cells - 2);
  if (static_cast<unsigned>(pos.x - 1) >= inner || static_cast<unsigned>(pos.y - 1) >= inner) {
    KennethMoveOnBorder(pos, dx, dy, arena, rng);
    return;
  }
  // Away from the border every neighbour is on the grid: the weights of the offset
  // in the frame where it is >= 0.
  static constexpr int kCx[5] = {1, 0, 1, 1, -1};
  static constexpr int kCy[5] = {0, 1, 1, -1, 1};
  const int fx = dx < 0 ? -1 : 1, fy = dy < 0 ? -1 : 1;
  double cum[5];
  KennethWeights(std::abs(dx), std::abs(dy), cum);
  const double u = rng.Uniform() * cum[4];
  int pick = 0;
  for (int j = 0; j < 5; ++j) pick += cum[j] <= u ? 1 : 0;
  // u < total always holds (U < 1); the guard keeps a rounding surprise on the grid.
  if (pick > 4) {
    pick = 0;
    for (int j = 1; j < 5; ++j) pick = cum[j] > cum[j - 1] ? j : pick;
  }
  pos.x += kCx[pick] * fx;
  pos.y += kCy[pick] * fy;
}

namespace {
void KennethMoveOnBorder(Cell& pos, int dx, int dy, const ArenaGeometry& arena, Rng& rng) {
  // On the border: the in-grid neighbours that are closer, weighted by the reduction.
  const double d0 = std::sqrt(static_cast<double>(dx * dx + dy * dy));
  double w[8];
  int ox[8], oy[8];
  int k = 0;
  double total = 0;
  for (int sy = -1; sy <= 1; ++sy) {
    for (int sx = -1; sx <= 1; ++sx) {
      if (sx == 0 && sy == 0) continue;
      const Cell c{pos.x + sx, pos.y + sy};
      if (!arena.InGrid(c)) continue;
      if (2 * (dx * sx + dy * sy) <= sx * sx + sy * sy) continue;  // not closer (exact test)
      const int ex = dx - sx, ey = dy - sy;
      const double red = d0 - std::sqrt(static_cast<double>(ex * ex + ey * ey));
      w[k] = red;
      ox[k] = sx;
      oy[k] = sy;
      total += red;
      ++k;
    }
  }
  FORMICA_THROW_UNLESS(k > 0, pos.x, pos.y, dx, dy);
  const double u = rng.Uniform() * total;
  double acc = 0;
  int pick = k - 1;
  for (int j = 0; j < k; ++j) {
    acc += w[j];
    if (u < acc) {
      pick = j;
      break;
    }
  }
  pos.x += ox[pick];
  pos.y += oy[pick];
}
}  // namespace

KennethTable KennethTable::For(int cells) {
  KennethTable t;
  if (cells > kMaxCells) return t;
  t.cells = cells;
  while ((1 << t.shift) < cells) ++t.shift;
  t.entries.resize(static_cast<std::size_t>(cells) << t.shift);
  for (int ax = 0; ax < cells; ++ax) {
    for (int ay = 0; ay < cells; ++ay) {
      if (ax <= 1 && ay <= 1) continue;  // adjacent or the target: no draw
      t.entries[(static_cast<std::size_t>(ax) << t.shift) + static_cast<std::size_t>(ay)] = MakeKennethEntry(ax, ay);
    }
  }
  return t;
}

}  // namespace formica::grid
