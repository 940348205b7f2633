#pragma once
/// @file
/// Errors: user-input errors (ConfigError, exit code 2) and broken preconditions.

#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

namespace formica {

/// An error in user input: a world, parameter or model file, or a command-line
/// value. what() reads `file:line: field: message` (line omitted when unknown).
/// The command line prints it and exits with code 2.
class ConfigError : public std::runtime_error {
 public:
  /// @param location  "file:line" or "file" or "--set key=value".
  /// @param field     dotted path of the offending field ("errors.detection_miss_rate"); may be empty.
  /// @param message   what is wrong, with the offending value.
  ConfigError(std::string location, std::string field, std::string message);

  const std::string& location() const { return location_; }
  const std::string& field() const { return field_; }
  const std::string& message() const { return message_; }
  /// The problems this error stands for: itself, or each entry of a ConfigErrors.
  std::vector<ConfigError> problems() const;

 protected:
  /// For ConfigErrors: `what` is the whole text; the parts are the first problem's.
  ConfigError(const std::string& what, const ConfigError& first);

 private:
  std::string location_;
  std::string field_;
  std::string message_;
};

/// Several problems found in one input; what() lists them one per line. It is a
/// ConfigError (located at the first problem), so one `catch (const ConfigError&)`
/// handles one problem and many alike.
class ConfigErrors : public ConfigError {
 public:
  /// @param errors  the problems, at least one.
  explicit ConfigErrors(const std::vector<ConfigError>& errors);
  const std::vector<ConfigError>& errors() const { return errors_; }

 private:
  std::vector<ConfigError> errors_;
};

namespace internal {
[[noreturn]] void ThrowPrecondition(const char* condition, const char* file, int line,
                                    const std::string& values);

inline void AppendValues(std::ostringstream&) {}
template <typename T, typename... Rest>
void AppendValues(std::ostringstream& os, const T& v, const Rest&... rest) {
  os << " [" << v << "]";
  AppendValues(os, rest...);
}
template <typename... T>
std::string FormatValues(const T&... v) {
  std::ostringstream os;
  AppendValues(os, v...);
  return os.str();
}
}  // namespace internal

}  // namespace formica

/// Always-on precondition check. Throws std::logic_error naming the condition,
/// the source location and the values given after it.
#define FORMICA_THROW_UNLESS(cond, ...)                                                 \
  do {                                                                                  \
    if (!(cond)) {                                                                      \
      ::formica::internal::ThrowPrecondition(#cond, __FILE__, __LINE__,                 \
                                             ::formica::internal::FormatValues(__VA_ARGS__)); \
    }                                                                                   \
  } while (0)
