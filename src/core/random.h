#pragma once
/// @file
/// Seeded random streams. Every random draw in formica comes from an `Rng`
/// whose seed was derived from the run's one seed with `DeriveSeed`, so the same
/// seed gives bit-identical results for any thread or process count.
///
/// The distributions are written here rather than taken from <random>: the
/// standard library's distributions are implementation-defined, so their
/// draws would differ between standard libraries.

#include <bit>
#include <cmath>
#include <cstdint>
#include <numbers>
#include <string>

namespace formica {

namespace internal {
/// The ziggurat's layer tables (built once; constants).
struct ZigguratTables {
  std::uint64_t k[256];
  double w[256];
  double f[256];
};
ZigguratTables BuildZiggurat();
/// The tables (inline, so that a normal draw makes no call through the PLT).
inline const ZigguratTables& Ziggurat() {
  static const ZigguratTables tables = BuildZiggurat();  // a constant, built once
  return tables;
}
inline constexpr double kZigguratR = 3.6541528853610088;  // start of the tail
/// A 64-bit word as the ziggurat reads it: its layer (the low 8 bits), its sign (the
/// next bit), its magnitude (the next 52) and the point x = +-magnitude w[layer].
struct ZigguratWord {
  unsigned layer;
  bool negative;
  std::uint64_t mag;
  double x;
};
inline ZigguratWord ReadZigguratWord(std::uint64_t r, const ZigguratTables& z) {
  const unsigned layer = static_cast<unsigned>(r & 0xff);
  r >>= 8;
  const bool negative = r & 1;
  const std::uint64_t mag = (r >> 1) & 0x000fffffffffffffull;  // 52 bits
  // Below 2^52 the signed conversion is exact (one instruction), and the product is >= 0,
  // so its sign goes on as a bit: -x bit for bit, without a branch on a coin flip.
  const double x = static_cast<double>(static_cast<std::int64_t>(mag)) * z.w[layer];
  return {layer, negative, mag, std::bit_cast<double>(std::bit_cast<std::uint64_t>(x) | (std::uint64_t{negative} << 63))};
}
}  // namespace internal

/// SplitMix64 finaliser: a bijective 64-bit mix with good avalanche.
constexpr std::uint64_t Mix64(std::uint64_t z) {
  z += 0x9E3779B97F4A7C15ull;
  z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
  z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
  return z ^ (z >> 31);
}

/// Derives a child seed from a parent seed and a tag (an index or a purpose).
/// Distinct (parent, tag) pairs give independent-looking seeds.
constexpr std::uint64_t DeriveSeed(std::uint64_t parent, std::uint64_t tag) {
  return Mix64(Mix64(parent) ^ Mix64(tag * 0xD1B54A32D192ED03ull + 0x8CB92BA72F3D8DD7ull));
}

/// Tags naming the purpose of a derived stream (one place, so no two uses collide).
enum class StreamTag : std::uint64_t {
  kLayout = 1,
  kBehaviour = 2,
  kController = 3,
  kMotion = 4,
  kSensorNoise = 5,
  kGa = 6,
  kEncoder = 7,   ///< physics: wheel encoder noise
  kCompass = 8,   ///< physics: compass bias and noise
  kRange = 9,     ///< physics: range sensor noise
  kDetector = 10, ///< physics: detector miss draws
  kImage = 11,    ///< physics: camera image noise (one stream per robot and frame)
  kMotor = 12,    ///< physics: the motor model's per-robot factors and per-turn slip
  kCompassDeviation = 13,  ///< physics: each robot's compass deviation curve
  kNestFix = 14,  ///< physics: the nest fix's bearing and range noise
};

/// Derives a seed for a stream of the given purpose and index (e.g. robot i).
constexpr std::uint64_t DeriveSeed(std::uint64_t parent, StreamTag tag, std::uint64_t index = 0) {
  return DeriveSeed(DeriveSeed(parent, static_cast<std::uint64_t>(tag)), index);
}

__extension__ typedef unsigned __int128 Uint128;  // GCC/Clang built-in

/// One random stream: SplitMix64 (Steele, Lea & Flood 2014), the golden-gamma Weyl
/// sequence from Mix64(seed) put through Mix64, with portable distributions. Its i-th
/// word is Mix64(Mix64(seed) + i gamma), so any point of the stream is reached at once
/// (LoadState) and a draw is an add and Mix64's two multiplies.
class Rng {
 public:
  explicit Rng(std::uint64_t seed = 0) : state_(Mix64(seed)), seed_(seed) {}

  /// Raw 64 random bits.
  std::uint64_t Next() {
    const std::uint64_t word = Mix64(state_);
    state_ += kGamma;
    return word;
  }

  /// Uniform on [0, 1) with 53 bits of resolution.
  double Uniform() { return static_cast<double>(Next() >> 11) * 0x1.0p-53; }

  /// Uniform on [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }

  /// True with probability p (p >= 1 always true, p <= 0 never).
  bool Bernoulli(double p) { return Uniform() < p; }

  /// Uniform integer in [0, n), n > 0, without modulo bias (Lemire's method).
  std::uint64_t UniformInt(std::uint64_t n) {
    Uint128 m = static_cast<Uint128>(Next()) * n;
    auto low = static_cast<std::uint64_t>(m);
    if (low < n) {
      const std::uint64_t threshold = (0 - n) % n;
      while (low < threshold) {
        m = static_cast<Uint128>(Next()) * n;
        low = static_cast<std::uint64_t>(m);
      }
    }
    return static_cast<std::uint64_t>(m >> 64);
  }

  /// Standard normal by the ziggurat method (Marsaglia & Tsang 2000, 256 layers,
  /// 52-bit mantissas): one 64-bit draw and a multiply in about 99% of calls.
  double Normal();

  /// Normal with the given mean and standard deviation.
  double Normal(double mean, double sd) { return mean + sd * Normal(); }

  /// Exponential with the given rate (mean 1/rate), rate > 0.
  double Exponential(double rate) { return -std::log1p(-Uniform()) / rate; }

  /// The generator's complete state as text (for checkpoints): its seed and the
  /// number of draws made, from which the stream is at once back at the same point.
  std::string SaveState() const;
  /// Restores a state written by SaveState; throws std::invalid_argument if malformed.
  void LoadState(const std::string& text);

 private:
  static constexpr std::uint64_t kGamma = 0x9E3779B97F4A7C15ull;  // Mix64's increment (odd)
  /// kGamma's inverse modulo 2^64 (Newton's iteration doubles the correct low bits).
  static constexpr std::uint64_t kGammaInverse = [] {
    std::uint64_t x = kGamma;  // correct to 3 bits: g * g = 1 mod 8 for odd g
    for (int i = 0; i < 5; ++i) x *= 2 - kGamma * x;
    return x;
  }();
  static_assert(kGamma * kGammaInverse == 1);

  std::uint64_t state_ = 0;  ///< Mix64(seed) + draws * kGamma
  std::uint64_t seed_ = 0;
};

inline double Rng::Normal() {
  const internal::ZigguratTables& z = internal::Ziggurat();
  for (;;) {
    const auto [layer, negative, mag, x] = internal::ReadZigguratWord(Next(), z);
    // Inside the layer's rectangle: accept at once.
    if (mag < z.k[layer]) return x;
    if (layer == 0) {
      // The tail beyond R (Marsaglia's exponential method).
      for (;;) {
        const double xx = -std::log1p(-Uniform()) / internal::kZigguratR;
        const double yy = -std::log1p(-Uniform());
        if (yy + yy > xx * xx) {
          return negative ? -(internal::kZigguratR + xx) : internal::kZigguratR + xx;
        }
      }
    }
    // The wedge: accept under the density.
    if ((z.f[layer - 1] - z.f[layer]) * Uniform() + z.f[layer] < std::exp(-0.5 * x * x)) return x;
  }
}

}  // namespace formica
