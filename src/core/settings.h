#pragma once
/// @file
/// A controller's fixed settings: typed, non-evolvable values with units that a
/// controller declares beside its evolvable parameters (e.g. a spiral's gap). The
/// values come from the world file's `robots.settings:` mapping and are validated
/// like the world's own keys (unknown key, wrong type, out of range, missing
/// required: each a ConfigError with file:line and the key, all of them listed).

#include <limits>
#include <string>
#include <vector>

#include "core/config.h"

namespace formica {

/// The declaration of one fixed setting of a controller.
struct SettingSpec {
  std::string name;         ///< key under `robots.settings:`, e.g. "gap_cells"
  std::string type;         ///< "number", "integer", "boolean" or "string"
  std::string unit;         ///< SI unit or "cells", "steps", ... ("" if none)
  std::string fallback;     ///< default as YAML text ("required" if none: the world must give it)
  std::string description;  ///< one sentence
  double min = -std::numeric_limits<double>::infinity();  ///< numbers and integers: smallest allowed
  double max = std::numeric_limits<double>::infinity();   ///< numbers and integers: largest allowed
};

/// The validated values of a controller's settings (defaults filled in); cheap to copy.
/// Asking for a name that was not declared, or as another type than declared, throws
/// std::invalid_argument naming the setting (a defect of the controller, not of the input).
class Settings {
 public:
  double Number(const std::string& name) const;
  long long Integer(const std::string& name) const;
  bool Boolean(const std::string& name) const;
  const std::string& String(const std::string& name) const;
  /// Whether a setting of that name was declared.
  bool Has(const std::string& name) const;
  /// The names, in declaration order.
  std::vector<std::string> Names() const;
  /// The value of a setting as text (numbers the shortest way that reads back exactly).
  std::string Text(const std::string& name) const;

  /// One value of each type (used by ReadSettings; tests may build Settings with them).
  void SetNumber(const std::string& name, double v);
  void SetInteger(const std::string& name, long long v);
  void SetBoolean(const std::string& name, bool v);
  void SetString(const std::string& name, const std::string& v);

  friend bool operator==(const Settings&, const Settings&) = default;

 private:
  struct Value {
    std::string name;
    std::string type;
    double number = 0;
    long long integer = 0;
    bool boolean = false;
    std::string text;
    friend bool operator==(const Value&, const Value&) = default;
  };
  const Value& Get(const std::string& name, const char* type) const;
  Value& Put(const std::string& name, const char* type);
  std::vector<Value> values_;
};

/// What is wrong with a controller's setting declarations, one sentence each ("" none):
/// an empty or dotted name, a name given twice, an unknown type, min > max or a NaN
/// bound, bounds on a boolean or string, a default that does not read as its type or
/// lies outside [min, max].
std::vector<std::string> SettingSpecProblems(const std::vector<SettingSpec>& specs);

/// Reads a controller's settings from `node` (the `robots.settings:` mapping, or
/// nullptr when the world has none) against its declarations: every key must be
/// declared, of its type and within [min, max]; a setting without a default must be
/// given; absent ones take their defaults. `where` locates a missing required
/// setting when `node` is null ("file:line" of `robots:`, or the file).
/// A mapping for a controller that declares no settings is an error. Throws
/// ConfigError (ConfigErrors listing every problem) naming file:line and the key
/// (robots.settings.NAME).
Settings ReadSettings(const ConfigNode* node, const std::vector<SettingSpec>& specs,
                      const std::string& controller_id, const std::string& where);

/// The defaults alone (as ReadSettings with no mapping); throws ConfigError when a
/// setting is required.
Settings DefaultSettings(const std::vector<SettingSpec>& specs, const std::string& controller_id);

/// One setting's declaration as one line of text, for `formica plugins` and docs:
/// "name (type, unit; default X; in [min, max]): description".
std::string DescribeSetting(const SettingSpec& spec);

}  // namespace formica
