#pragma once
/// @file
/// What a physics robot is doing (the executive's mode), and the number of modes, which
/// sizes the arrays indexed by mode (PhysicsMetrics::mode_periods).

#include <cstddef>
#include <cstdint>

namespace formica::physics {

/// What a physics robot is doing.
enum class PhysicsMode : std::uint8_t {
  kDeparting,    ///< travelling to the trip's target
  kSearchTurn,   ///< turning in place to the search heading
  kSearchMove,   ///< driving one search step
  kApproaching,  ///< driving to a seen tag
  kCounting,     ///< turning once in place (or sweeping), counting tags around a find
  kReturning,    ///< travelling to the nest
  kScripted,     ///< under a test's direct wheel commands
};

/// The number of PhysicsMode values: the size of arrays indexed by mode.
inline constexpr std::size_t kPhysicsModeCount = 7;
static_assert(static_cast<std::size_t>(PhysicsMode::kScripted) + 1 == kPhysicsModeCount);

}  // namespace formica::physics
