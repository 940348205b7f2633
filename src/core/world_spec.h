#pragma once
/// @file
/// The world description: loaded and validated once, never changed afterwards.

#include <algorithm>
#include <cstdint>
#include <memory>
#include <string>
#include <vector>

#include "core/config.h"
#include "core/geometry.h"
#include "core/plugin.h"
#include "core/schema.h"

namespace formica {

class Engine;
class EngineData;
class Registry;

/// A distance-dependent Gaussian error (the lab's measured model, docs/iant-robot.md): per axis
/// a = 0 (x), 1 (y), sd = max(slope[a] * d + intercept_m[a], 0) m at a distance d m
/// from the nest centre.
struct DistanceError {
  bool on = false;
  double slope[2] = {0, 0};        ///< m of sd per m of distance, >= 0
  double intercept_m[2] = {0, 0};  ///< m (negative: no error below the root)
  double Sd(int axis, double distance_m) const {
    return std::max(slope[axis] * distance_m + intercept_m[axis], 0.0);
  }
};

/// Injected error models (docs/model.md §3). Both σ readings are kept explicit.
struct ErrorSpec {
  /// How the positional σ was given in the file.
  enum class SigmaReading { kCells, kMetres };
  SigmaReading sigma_reading = SigmaReading::kCells;
  double positional_sigma_cells = 0.0;  ///< Gaussian σ per axis, in cells (derived if given in m)
  double detection_miss_rate = 0.0;     ///< d_e in [0, 1)
  /// The lab's measured model (grid only; not with a σ above 0): where a find is
  /// recorded (`errors.localisation`) and where a trip to a remembered place ends
  /// (`errors.travel`), each by the distance of the find or the target from the nest.
  DistanceError localisation, travel;
  /// Each robot's constant dead-reckoning bias (grid only; off at 0): an odometry scale
  /// exp(N(0, scale_sd)) and a heading offset N(0, heading_sd_rad), drawn once per robot and
  /// evaluation. A robot records a find at the nest plus its offset scaled and turned by its
  /// own bias, and a trip ends where its own biased offset reaches the target: so a robot
  /// going back to its own find undoes its bias, and one sent to another's does not.
  struct RobotBias {
    double scale_sd = 0.0;
    double heading_sd_rad = 0.0;
    bool on() const { return scale_sd > 0 || heading_sd_rad > 0; }
  } robot_bias;
  bool neighbour_miss_given = false;  ///< errors.neighbour_miss_rate given
  double neighbour_miss_rate = 0.0;   ///< in [0, 1)
  /// The chance to miss each neighbour in a count: its own key, else d_e (the study's).
  double NeighbourMissRate() const { return neighbour_miss_given ? neighbour_miss_rate : detection_miss_rate; }
};

/// An immutable world description. The plug-in pointers refer into the Registry
/// the world was loaded with, which must outlive it.
struct WorldSpec {
  std::string file;        ///< where it was loaded from
  std::uint64_t hash = 0;  ///< FNV-1a of the file's bytes plus the overrides
  std::vector<ConfigOverride> overrides;

  ArenaGeometry arena;
  int robots = 6;
  double duration_s = 1800.0;
  /// Where the length was given ("file:line", or "--set key=value"; the file alone
  /// for the default) and under which key, for the engines' checks of it.
  std::string duration_location;
  std::string duration_key = "evaluation.duration_s";
  ErrorSpec errors;

  std::string engine_id;
  std::string controller_id;
  std::string layout_id;
  const Engine* engine = nullptr;
  const ControllerPlugin* controller = nullptr;
  /// The controller's fixed settings (`robots.settings:`), validated, defaults filled in.
  Settings settings;
  /// Where the controller came from: "built-in" or its plug-in library's path.
  std::string controller_origin = "built-in";
  std::shared_ptr<const LayoutGenerator> layout;
  /// What the engine derived from this world at load (Engine::Prepare).
  std::shared_ptr<const EngineData> engine_data;
};

/// Draws the layout of `world` from `rng` and checks what its generator returned (a
/// plug-in's is not trusted): every cell on the lattice, none twice, as many as its
/// resource_count(). Throws std::runtime_error naming the layout and the first fault.
Layout DrawLayout(const WorldSpec& world, Rng& rng);

/// Reads a world from YAML; reports every problem it finds at once (ConfigErrors)
/// or a single one (ConfigError).
WorldSpec ReadWorldSpec(const ConfigNode& root, const Registry& registry);

/// Loads and validates a world file with `--set` overrides applied.
WorldSpec LoadWorldFile(const std::string& path, const std::vector<ConfigOverride>& overrides,
                        const Registry& registry);

/// The keys of the world file itself (core/schema.h), read against `registry` (which
/// must outlive the schema; null for the reference alone): the defaults of
/// robots.controller and layout.type are its declared ones (Registry::SetDefaults).
Schema<WorldSpec> WorldKeySchema(const Registry* registry);

/// The keys of the world file itself, for `formica plugins` and docs.
std::vector<KeyDoc> WorldKeys(const Registry* registry = nullptr);

/// Bounds of the world file's numbers (docs/model.md §2): an evaluation lasts at most
/// kMaxDurationS seconds (116 days: tick and step counters cannot overflow), an
/// arena side lies in [kMinArenaM, kMaxArenaM] metres and a positional sigma is at
/// most kMaxSigmaCells cells.
inline constexpr double kMaxDurationS = 1e7;
inline constexpr double kMinArenaM = 0.01;
inline constexpr double kMaxArenaM = 1e4;
inline constexpr double kMaxSigmaCells = 1e4;

}  // namespace formica
