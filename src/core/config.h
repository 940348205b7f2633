#pragma once
/// @file
/// Reading YAML configuration with errors that name the file, line and field.
///
/// A `ConfigNode` is a view of one YAML node that remembers where it came from
/// (file and line, or a `--set` override) and its dotted path. Mappings declare
/// the keys they accept with `ExpectKeys`; any other key is an error.

#include <cstdint>
#include <memory>
#include <optional>
#include <string>
#include <string_view>
#include <vector>

#include <yaml-cpp/yaml.h>

#include "core/error.h"

namespace formica {

/// Where a YAML tree came from: the file name and the overrides applied to it.
struct ConfigSource {
  std::string file;
  /// Dotted paths set on the command line, with the text the user gave.
  std::vector<std::pair<std::string, std::string>> overrides;
};

/// One `--set key=value` override.
struct ConfigOverride {
  std::string path;   ///< dotted path, e.g. "errors.positional_sigma_cells"
  std::string value;  ///< YAML text of the value
  /// Parses "a.b=value"; throws ConfigError naming the text when malformed.
  static ConfigOverride Parse(std::string_view text);
};

/// A view of one YAML node with its origin, for reading with clear errors.
class ConfigNode {
 public:
  ConfigNode(YAML::Node node, std::shared_ptr<const ConfigSource> source, std::string path);

  /// Loads a YAML file and applies overrides (each must name a mapping path).
  /// Throws ConfigError for a file ReadInputFile refuses, a YAML syntax error, a key
  /// given twice in one mapping, nesting deeper than kMaxYamlDepth or a bad override.
  static ConfigNode LoadFile(const std::string& file,
                             const std::vector<ConfigOverride>& overrides = {});
  /// Parses YAML text (tests and inline configs); `name` stands for the file.
  static ConfigNode LoadString(const std::string& text, const std::string& name,
                               const std::vector<ConfigOverride>& overrides = {});

  /// Dotted path of this node ("" for the root).
  const std::string& path() const { return path_; }
  /// "file:line" (1-based) or "--set key=value" for an overridden node.
  std::string Location() const;
  /// True if this node was given (or made) by a `--set` override.
  bool FromOverride() const { return Location().rfind("--set ", 0) == 0; }
  const std::string& file() const { return source_->file; }
  const YAML::Node& yaml() const { return node_; }

  bool IsMap() const { return node_.IsMap(); }
  bool IsSequence() const { return node_.IsSequence(); }
  bool IsScalar() const { return node_.IsScalar(); }
  bool IsNull() const { return !node_.IsDefined() || node_.IsNull(); }

  /// Throws ConfigError at this node unless it is a mapping.
  void RequireMap() const;
  /// Throws ConfigError (ConfigErrors when several) for each key not in `allowed`,
  /// naming the allowed ones.
  void ExpectKeys(std::initializer_list<std::string_view> allowed) const;
  void ExpectKeys(const std::vector<std::string>& allowed) const;
  /// True if this mapping has the key.
  bool Has(std::string_view key) const;
  /// The child under `key`; throws "missing required field" if absent.
  ConfigNode Child(std::string_view key) const;
  /// The child under `key`, or nullopt if absent.
  std::optional<ConfigNode> Find(std::string_view key) const;
  /// The elements of a sequence.
  std::vector<ConfigNode> Elements() const;
  /// The keys of a mapping, in file order.
  std::vector<std::string> Keys() const;

  /// Scalar conversions; each throws ConfigError naming this node on a wrong type.
  double AsDouble() const;        ///< any finite number
  long long AsInt() const;        ///< an integer (no fraction)
  bool AsBool() const;
  std::string AsString() const;

  /// Convenience getters with a default for absent keys.
  double GetDouble(std::string_view key, double fallback) const;
  long long GetInt(std::string_view key, long long fallback) const;
  std::string GetString(std::string_view key, const std::string& fallback) const;
  bool GetBool(std::string_view key, bool fallback) const;

  /// Throws ConfigError located at this node.
  [[noreturn]] void Fail(const std::string& message) const;
  /// Returns a ConfigError located at this node (to collect several).
  ConfigError Error(const std::string& message) const;

 private:
  std::string ChildPath(std::string_view key) const;

  YAML::Node node_;
  std::shared_ptr<const ConfigSource> source_;
  std::string path_;
  int line_ = -1;  // 0-based line of the node, -1 if unknown
};

/// For a check that joins two keys: the node to blame for a breach. The one given by a
/// `--set` when only one of them was (the change just made), else `first`.
inline const ConfigNode& Blame(const ConfigNode& first, const ConfigNode& second) {
  return second.FromOverride() && !first.FromOverride() ? second : first;
}

/// The largest input file formica reads (world, parameter, experiment, URDF files).
inline constexpr std::uintmax_t kMaxInputFileBytes = std::uintmax_t{16} << 20;
/// The deepest nesting of mappings and lists accepted in a YAML file.
inline constexpr int kMaxYamlDepth = 64;

/// Reads a whole input file. Throws ConfigError naming the file when it cannot be
/// opened or read, is not a regular file (a directory, a device such as /dev/zero,
/// a pipe) or is larger than kMaxInputFileBytes.
std::string ReadInputFile(const std::string& path);

/// Formats a double the shortest way that reads back to the same bits.
std::string FormatDouble(double v);

/// Parses a whole string as a double (exactly, subnormals included); nullopt if it is not one.
std::optional<double> ParseDouble(std::string_view text);

}  // namespace formica
