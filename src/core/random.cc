#include "core/random.h"

#include <sstream>
#include <stdexcept>

namespace formica::internal {

// Builds the 256-layer tables for a 52-bit mantissa: layer i has right edge
// x_i; k[i] is the fraction of layer i wholly under the density, scaled to
// 2^52; w[i] = x_i / 2^52; f[i] = exp(-x_i^2 / 2). Layer 0 is the base strip
// plus the tail, of the same area v as every other layer.
ZigguratTables BuildZiggurat() {
  ZigguratTables t{};
  const double m = 0x1.0p52;
  const double v = 0.00492867323399;  // area of each layer
  double dn = kZigguratR;
  double tn = dn;
  const double q = v / std::exp(-0.5 * dn * dn);
  t.k[0] = static_cast<std::uint64_t>((dn / q) * m);
  t.k[1] = 0;
  t.w[0] = q / m;
  t.w[255] = dn / m;
  t.f[0] = 1.0;
  t.f[255] = std::exp(-0.5 * dn * dn);
  for (int i = 254; i >= 1; --i) {
    dn = std::sqrt(-2.0 * std::log(v / dn + std::exp(-0.5 * dn * dn)));
    t.k[i + 1] = static_cast<std::uint64_t>((dn / tn) * m);
    tn = dn;
    t.f[i] = std::exp(-0.5 * dn * dn);
    t.w[i] = dn / m;
  }
  return t;
}

}  // namespace formica::internal

namespace formica {

// The text names the generator, so that a state another generator wrote (PCG64's
// "seed draws", before formica moved to SplitMix64) is refused, not resumed on
// another stream.
constexpr const char* kStateTag = "splitmix64";

std::string Rng::SaveState() const {
  const std::uint64_t draws = (state_ - Mix64(seed_)) * kGammaInverse;
  return std::string(kStateTag) + " " + std::to_string(seed_) + " " + std::to_string(draws);
}

void Rng::LoadState(const std::string& text) {
  std::istringstream is(text);
  std::string tag, rest;
  std::uint64_t seed = 0, draws = 0;
  if (!(is >> tag) || tag != kStateTag) {
    throw std::invalid_argument("random generator state '" + text + "' is not a " + kStateTag +
                                " state (a checkpoint written before formica's generator became SplitMix64 cannot be resumed)");
  }
  if (!(is >> seed >> draws) || (is >> rest)) throw std::invalid_argument("malformed random generator state");
  seed_ = seed;
  state_ = Mix64(seed) + draws * kGamma;
}

}  // namespace formica
