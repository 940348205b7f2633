#include "foraging/layouts.h"

#include <cmath>
#include <numbers>
#include <utility>
#include <stdexcept>

#include "core/diagnostics.h"
#include "core/schema.h"

namespace formica::foraging {

PilesLayout::PilesLayout(int singles, std::vector<PileGroup> piles)
    : singles_(singles), piles_(std::move(piles)) {
  FORMICA_THROW_UNLESS(singles_ >= 0, singles_);
  for (const PileGroup& g : piles_) FORMICA_THROW_UNLESS(g.count >= 0 && g.size >= 1, g.count, g.size);
}

int PilesLayout::resource_count() const {
  int n = singles_;
  for (const PileGroup& g : piles_) n += g.count * g.size;
  return n;
}

std::string PilesLayout::Misfit(const ArenaGeometry& arena) const {
  const long long n = arena.cells;
  const long long cells = n * n;
  long long total = singles_, piles = 0;
  for (const PileGroup& g : piles_) {
    total += static_cast<long long>(g.count) * g.size;
    piles += g.count;
  }
  const std::string lattice = std::to_string(n) + "x" + std::to_string(n) + " lattice";
  if (total > cells / 2) {
    return "a layout of " + std::to_string(total) + " resources does not fit a " + lattice + ": at most " +
           std::to_string(cells / 2) + " (half its cells)";
  }
  if (piles == 0) return "";
  if (n < 7) {
    return "pile centres lie in [2, cells-5] per axis, so piles need arena.cells >= 7 (got " + std::to_string(n) + ")";
  }
  const long long room = (n - 6) * (n - 6);
  if (9 * piles > room / 2) {
    return std::to_string(piles) + " piles cannot be kept 2 cells apart with centres in [2, " + std::to_string(n - 5) +
           "] on a " + lattice + ": at most " + std::to_string(room / 18);
  }
  return "";
}

namespace {
// (cos t, sin t) for |t| <= pi/4 + 1e-6 by their Taylor series to t^14 and t^13: the
// first terms left out are below 2e-14 there.
void SinCosReduced(double t, double& c, double& s) {
  const double t2 = t * t;
  c = 1 + t2 * (-1.0 / 2 + t2 * (1.0 / 24 + t2 * (-1.0 / 720 + t2 * (1.0 / 40320 + t2 * (-1.0 / 3628800 +
      t2 * (1.0 / 479001600 + t2 * (-1.0 / 87178291200.0)))))));
  s = t * (1 + t2 * (-1.0 / 6 + t2 * (1.0 / 120 + t2 * (-1.0 / 5040 + t2 * (1.0 / 362880 + t2 * (-1.0 / 39916800 +
      t2 * (1.0 / 6227020800.0)))))));
}

// How far x lies from the nearest rounding boundary (a half-integer).
double FromBoundary(double x) { return std::fabs(x - std::floor(x) - 0.5); }
}  // namespace

Cell PolarCell(Cell centre, double r, double a) {
  const auto libm = [&] {
    return Cell{static_cast<int>(RoundHalfAwayAny(centre.x + r * std::cos(a))),
                static_cast<int>(RoundHalfAwayAny(centre.y + r * std::sin(a)))};
  };
  constexpr double kMaxAngle = 0x1.0p20;
  if (!(std::fabs(a) <= kMaxAngle) || !(std::fabs(r) < 1e6)) return libm();
  // a = k pi/2 + t with |t| <= pi/4 (to within the reduction's rounding): pi/2 in two
  // parts, the first with 33 bits so that k * kHalfPiHi is exact for |k| < 2^20.
  constexpr double kHalfPiHi = 1.5707963267341256;        // pi/2 to 33 bits
  constexpr double kHalfPiLo = 6.0771005065061922e-11;    // pi/2 - kHalfPiHi
  const double k = std::nearbyint(a * (2 / std::numbers::pi));
  const double t = (a - k * kHalfPiHi) - k * kHalfPiLo;
  double c = 0, s = 0;
  SinCosReduced(t, c, s);
  switch (static_cast<long>(k) & 3) {
    case 0: break;
    case 1: std::swap(c, s), c = -c; break;
    case 2: c = -c, s = -s; break;
    default: std::swap(c, s), s = -s; break;
  }
  const double x = centre.x + r * c, y = centre.y + r * s;
  // Each of cos and sin is within 3e-14 of libm's (the series' 2e-14, the reduction's
  // and the evaluation's few 1e-16, libm's ulp), so 1e-13 r and the sums' rounding bound
  // how far x and y lie from libm's; farther than that from a boundary, they round alike.
  const double margin = 1e-13 * std::fabs(r) + 1e-12 * (std::fabs(x) + std::fabs(y) + 1);
  if (FromBoundary(x) <= margin || FromBoundary(y) <= margin) return libm();
  return Cell{static_cast<int>(RoundHalfAway(x)), static_cast<int>(RoundHalfAway(y))};
}

Layout PilesLayout::Generate(const ArenaGeometry& arena, Rng& rng) const {
  const int n = arena.cells;
  const long cells = static_cast<long>(n) * n;
  if (const std::string why = Misfit(arena); !why.empty()) throw std::runtime_error(why);
  std::vector<std::uint8_t> occupied(static_cast<std::size_t>(cells), 0);
  auto at = [&](Cell c) -> std::uint8_t& {
    return occupied[static_cast<std::size_t>(c.y) * static_cast<std::size_t>(n) + static_cast<std::size_t>(c.x)];
  };
  Layout layout;
  layout.resources.reserve(static_cast<std::size_t>(resource_count()));
  auto place = [&](Cell c) {
    at(c) = 1;
    layout.resources.push_back(c);
  };

  // Singles anywhere on the lattice, redrawn while occupied.
  for (int i = 0; i < singles_; ++i) {
    Cell c;
    do {
      c = Cell{static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(n))),
               static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(n)))};
    } while (at(c));
    place(c);
  }

  // Piles: a centre away from earlier centres, then each resource on its own.
  const int lo = 2, hi = n - 5;  // hi >= lo wherever there are piles (Misfit)
  std::vector<Cell> centres;
  auto clip = [n](long v) { return static_cast<int>(v < 0 ? 0 : (v >= n ? n - 1 : v)); };
  for (const PileGroup& g : piles_) {
    for (int p = 0; p < g.count; ++p) {
      Cell centre;
      long tries = 0;
      bool near = true;
      while (near) {
        if (++tries > 1000000) throw std::runtime_error("cannot place pile centres 2 cells apart");
        centre = Cell{lo + static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(hi - lo + 1))),
                      lo + static_cast<int>(rng.UniformInt(static_cast<std::uint64_t>(hi - lo + 1)))};
        near = false;
        for (const Cell& e : centres) {
          const double dx = centre.x - e.x, dy = centre.y - e.y;
          if (std::sqrt(dx * dx + dy * dy) < 2.0) near = true;
        }
      }
      centres.push_back(centre);
      for (int k = 0; k < g.size; ++k) {
        double radius = 2.0;
        while (true) {
          const double r = rng.Uniform(0.0, radius);
          const double a = rng.Uniform(0.0, 2 * std::numbers::pi);
          const Cell polar = PolarCell(centre, r, a);
          const Cell c{clip(polar.x), clip(polar.y)};
          if (!at(c)) {
            place(c);
            break;
          }
          radius += 1.0;
          if (radius > 8.0 * n) throw std::runtime_error("cannot place a pile resource");
        }
      }
    }
  }
  return layout;
}

PilesLayoutPlugin::PilesLayoutPlugin(std::string id, std::string description, int singles,
                                     std::vector<PileGroup> piles)
    : id_(std::move(id)), description_(std::move(description)), singles_(singles), piles_(std::move(piles)) {}

namespace {

// What a piles layout's section gives: the singles and the pile groups.
struct PilesConfig {
  int singles = 0;
  std::vector<PileGroup> piles;
};

std::string PilesText(const std::vector<PileGroup>& piles) {
  std::string pl;
  for (const PileGroup& g : piles) {
    pl += (pl.empty() ? "" : ", ") + std::string("{count: ") + std::to_string(g.count) +
          ", size: " + std::to_string(g.size) + "}";
  }
  return "[" + pl + "]";
}

// The keys of a piles layout's section (layout:, beside its type), declared once for the
// reader and the reference (core/schema.h).
const Schema<PilesConfig>& PilesKeys() {
  static const Schema<PilesConfig> schema = [] {
    Schema<PilesConfig> s;
    s.Integer("singles", &PilesConfig::singles, "resources", 0, 1000000,
              "single resources, each at a uniform random free cell");
    KeyInfo piles{"piles", KeyType::kList, "resources", {}, {}, "", {},
                  "pile groups, placed in order after the singles (count in [0, 100000], size in [1, 100000])"};
    piles.shape = "{count, size}";
    s.Custom(
        piles,
        [](const ConfigNode& p, PilesConfig& c) {
          c.piles.clear();
          long long total = c.singles;
          for (const ConfigNode& e : p.Elements()) {
            e.ExpectKeys({"count", "size"});
            const long long count = e.Child("count").AsInt();
            const long long size = e.Child("size").AsInt();
            if (count < 0 || count > 100000) e.Child("count").Fail("must be in [0, 100000] (got " + std::to_string(count) + ")");
            if (size < 1 || size > 100000) e.Child("size").Fail("must be in [1, 100000] (got " + std::to_string(size) + ")");
            total += count * size;  // at most 1e10 a group: no overflow before the check below
            if (total > kMaxResources) {
              e.Fail("the layout holds " + std::to_string(total) + " resources so far; at most " +
                     std::to_string(kMaxResources) + " (half the largest lattice's cells)");
            }
            c.piles.push_back(PileGroup{static_cast<int>(count), static_cast<int>(size)});
          }
        },
        [](const PilesConfig& c) { return PilesText(c.piles); });
    return s;
  }();
  return schema;
}

}  // namespace

std::vector<KeyDoc> PilesLayoutPlugin::keys() const { return PilesKeys().Docs({singles_, piles_}, "layout."); }

std::shared_ptr<const LayoutGenerator> PilesLayoutPlugin::Configure(const ConfigNode& layout) const {
  PilesConfig c{singles_, piles_};
  Diagnostics problems;
  PilesKeys().Read(layout, c, problems, "", {"type"});  // (layout.type chose this plug-in)
  problems.ThrowIfAny();
  return std::make_shared<PilesLayout>(c.singles, c.piles);
}

PilesLayout PowerLawLayout() { return PilesLayout(64, {{16, 4}, {4, 16}, {1, 64}}); }

}  // namespace formica::foraging
