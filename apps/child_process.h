#pragma once
// Child processes: of this executable (`wbmppi eval`, `wbmppi sweep`), and the scheduler's
// commands (sbatch, squeue, scancel) of `wbmppi sweep --executor slurm`.

#include <sys/types.h>

#include <string>
#include <vector>

namespace wbmppi::app {

/// Runs this executable (/proc/self/exe) with `args` (not including argv[0]), stdout and stderr
/// redirected to `log`. Returns the pid; throws ConfigError if fork fails.
pid_t SpawnSelf(const std::vector<std::string>& args, const std::string& log);

/// Runs the program `argv[0]` (looked up in PATH) with `argv`, waits for it and returns its exit
/// status (as from waitpid; -1 if it could not be started), its stdout and stderr in `output`.
int Capture(const std::vector<std::string>& argv, std::string* output);

/// The absolute path of this executable.
std::string SelfPath();

}  // namespace wbmppi::app
