#include "core/diagnostics.h"

namespace formica {

bool Diagnostics::Try(const std::function<void()>& f) {
  try {
    f();
  } catch (const ConfigError& e) {
    Add(e);
    return false;
  }
  return true;
}

void Diagnostics::Add(const ConfigError& e) {
  for (ConfigError& one : e.problems()) errors_.push_back(std::move(one));
}

void Diagnostics::Add(std::string location, std::string field, std::string message) {
  errors_.emplace_back(std::move(location), std::move(field), std::move(message));
}

void Diagnostics::AddAll(const std::vector<ConfigError>& errors) {
  for (const ConfigError& e : errors) Add(e);
}

void Diagnostics::ThrowIfAny() const {
  if (errors_.size() == 1) throw errors_.front();
  if (!errors_.empty()) throw ConfigErrors(errors_);
}

}  // namespace formica
