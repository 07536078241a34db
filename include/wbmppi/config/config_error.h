#pragma once
/// @file
/// The one exception type that configuration and setup code throws.

#include <stdexcept>
#include <string>

namespace wbmppi {

/// Thrown by setup code (config loading, model loading, constructor validation) with a message that
/// names the file, the field and the allowed range. Never thrown from a planning iteration.
class ConfigError : public std::runtime_error {
 public:
  explicit ConfigError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace wbmppi
