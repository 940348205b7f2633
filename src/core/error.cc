#include "core/error.h"

#include <vector>

namespace formica {

namespace {
std::string Compose(const std::string& location, const std::string& field,
                    const std::string& message) {
  std::string s = location;
  if (!field.empty()) s += (s.empty() ? "" : ": ") + field;
  s += (s.empty() ? "" : ": ") + message;
  return s;
}

std::string ComposeAll(const std::vector<ConfigError>& errors) {
  std::string s;
  for (const ConfigError& e : errors) {
    if (!s.empty()) s += "\n";
    s += e.what();
  }
  return s;
}
}  // namespace

ConfigError::ConfigError(std::string location, std::string field, std::string message)
    : std::runtime_error(Compose(location, field, message)),
      location_(std::move(location)),
      field_(std::move(field)),
      message_(std::move(message)) {}

ConfigError::ConfigError(const std::string& what, const ConfigError& first)
    : std::runtime_error(what), location_(first.location_), field_(first.field_), message_(first.message_) {}

std::vector<ConfigError> ConfigError::problems() const {
  if (const auto* many = dynamic_cast<const ConfigErrors*>(this)) return many->errors();
  return {*this};
}

ConfigErrors::ConfigErrors(const std::vector<ConfigError>& errors)
    : ConfigError(ComposeAll(errors), errors.empty() ? ConfigError("", "", "no problems") : errors.front()),
      errors_(errors) {}

namespace internal {
void ThrowPrecondition(const char* condition, const char* file, int line,
                       const std::string& values) {
  throw std::logic_error(std::string(file) + ":" + std::to_string(line) +
                         ": precondition failed: " + condition + values);
}
}  // namespace internal

}  // namespace formica
