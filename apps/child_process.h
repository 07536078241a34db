#pragma once
// Child processes of this executable (`wbmppi eval`, `wbmppi sweep`).

#include <sys/types.h>

#include <string>
#include <vector>

namespace wbmppi::app {

/// Runs this executable (/proc/self/exe) with `args` (not including argv[0]), stdout and stderr
/// redirected to `log`. Returns the pid; throws ConfigError if fork fails.
pid_t SpawnSelf(const std::vector<std::string>& args, const std::string& log);

/// The absolute path of this executable.
std::string SelfPath();

}  // namespace wbmppi::app
