#pragma once
/// @file
/// Controller parameters: their declaration (name, unit, initial distribution)
/// and a genome (one value per declared parameter). A controller declares its
/// parameters once; loading, saving, logging and the GA all work from that list.

#include <string>
#include <vector>

#include "core/config.h"
#include "core/random.h"

namespace formica {

class Registry;

/// The distribution a GA draws a parameter's initial value from.
struct InitialDistribution {
  enum class Kind { kUniform, kExponential };
  Kind kind = Kind::kUniform;
  double a = 0.0;  ///< uniform: lower bound; exponential: rate
  double b = 1.0;  ///< uniform: upper bound; exponential: unused

  static InitialDistribution Uniform(double lo, double hi) { return {Kind::kUniform, lo, hi}; }
  static InitialDistribution Exponential(double rate) { return {Kind::kExponential, rate, 0.0}; }

  /// Draws one value.
  double Sample(Rng& rng) const {
    return kind == Kind::kUniform ? rng.Uniform(a, b) : rng.Exponential(a);
  }
  /// Human-readable form, e.g. "U(0, 1)" or "Exp(rate 5)".
  std::string ToString() const;
};

/// One evolvable parameter of a controller.
struct ParameterSpec {
  std::string name;         ///< key in parameter files, e.g. "travel_give_up"
  std::string symbol;       ///< short symbol, e.g. "p_st"
  std::string unit;         ///< e.g. "probability per travel step"
  std::string description;  ///< one sentence
  InitialDistribution initial;
};

/// The values of a controller's parameters, in declaration order.
struct Genome {
  std::vector<double> values;
  friend bool operator==(const Genome&, const Genome&) = default;
};

/// Checks a genome against the declaration: one finite value >= 0 per parameter.
/// Throws std::invalid_argument naming the first offending parameter.
void ValidateGenome(const std::vector<ParameterSpec>& specs, const Genome& genome);

/// Reads a parameter file: a YAML mapping from each declared name to a value
/// (an optional `controller:` key names the controller it is for). Every
/// parameter must be present, finite and >= 0; unknown keys are errors.
/// A file for another controller (its `controller:` key, or, given `registry`,
/// keys that are all another registered controller's parameters) is refused
/// as that, alone: the error is at the `controller:` key (file:line) and names both
/// controllers and, when given, `world_file` (the world whose controller it is not for).
/// Otherwise throws ConfigError (ConfigErrors listing every problem) naming file,
/// line and field.
Genome ReadGenome(const ConfigNode& root, const std::vector<ParameterSpec>& specs,
                  const std::string& controller_id, const Registry* registry = nullptr,
                  const std::string& world_file = "");

/// The controller the parameter file at `path` is for: the one its `controller:` key
/// names, else the registered controller whose parameters its keys all are when they are
/// not all `default_controller`'s, else `default_controller`. Throws ConfigError if the
/// file cannot be read as YAML.
std::string ParameterFileController(const std::string& path, const std::string& default_controller,
                                    const Registry& registry);

/// The id of the first registered controller whose parameters include every one of
/// `keys` ("" when none does, or when `keys` is empty).
std::string ControllerWithParameters(const std::vector<std::string>& keys, const Registry& registry);

/// Loads a parameter file from disk (see ReadGenome).
Genome LoadGenomeFile(const std::string& path, const std::vector<ParameterSpec>& specs,
                      const std::string& controller_id, const Registry* registry = nullptr,
                      const std::string& world_file = "");

/// Writes a genome as a parameter file (with the units as comments), readable by
/// LoadGenomeFile. `header` lines are written as comments at the top.
std::string GenomeToYaml(const std::vector<ParameterSpec>& specs, const Genome& genome,
                         const std::string& controller_id, const std::string& header = "");

}  // namespace formica
