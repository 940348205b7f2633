#pragma once
/// @file
/// Collecting every problem of an input, so that one run reports all of them
/// (after Drake's DiagnosticPolicy: readers report to a collector instead of
/// throwing at the first problem, and the collector decides when to throw).

#include <functional>
#include <string>
#include <vector>

#include "core/error.h"

namespace formica {

/// Collects ConfigErrors found while reading one input. Readers call Try around
/// each independent check (or Add for a problem found without throwing) and
/// ThrowIfAny where later steps need the earlier ones to have succeeded.
class Diagnostics {
 public:
  /// Runs `f`, keeping the ConfigError it throws (each entry of a ConfigErrors).
  /// Any other exception propagates. Returns true when `f` threw no ConfigError.
  bool Try(const std::function<void()>& f);
  /// Records one problem (each entry, when `e` is a ConfigErrors).
  void Add(const ConfigError& e);
  /// Records one problem built from its parts (see ConfigError).
  void Add(std::string location, std::string field, std::string message);
  /// Records every problem of a list.
  void AddAll(const std::vector<ConfigError>& errors);

  bool empty() const { return errors_.empty(); }
  std::size_t size() const { return errors_.size(); }
  const std::vector<ConfigError>& errors() const { return errors_; }

  /// Throws what was collected: the ConfigError itself when there is one,
  /// a ConfigErrors listing all of them when there are several; nothing when none.
  void ThrowIfAny() const;

 private:
  std::vector<ConfigError> errors_;
};

}  // namespace formica
