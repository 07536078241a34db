#pragma once
/// @file
/// The exception for failed file, folder, process and transport operations.

#include <stdexcept>
#include <string>

namespace wbmppi {

/// Thrown when reading or writing outside the config fails: an output file or folder that cannot
/// be written, a log that cannot be read back, a child process that cannot start, a transport that
/// cannot open. The message names the path (or URL) and the reason. The `wbmppi` command exits
/// with code 3 on it (ConfigError: 2, anything else: 1; README, "Errors and exit codes").
class IoError : public std::runtime_error {
 public:
  explicit IoError(const std::string& message) : std::runtime_error(message) {}
};

}  // namespace wbmppi
