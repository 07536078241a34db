#pragma once
// The one process pool of `wbmppi eval` and `wbmppi sweep`: child processes of this executable,
// at most N at a time, interruptible, every finished child reported as it exits.

#include <sys/types.h>

#include <cstddef>
#include <functional>
#include <string>
#include <vector>

namespace wbmppi::app {

/// One child: the arguments after argv[0] and the file its stdout and stderr go to.
struct ChildJob {
  std::vector<std::string> args;
  std::string log;
};

/// Runs `jobs` as child processes, at most `parallel` at a time, in order. While it runs, SIGINT
/// and SIGTERM stop the start of further jobs and are forwarded (as SIGTERM) to the running
/// children, which end their runs cleanly (logs kept, exit 130); Run() then waits for them.
/// `on_start(i)` is called before job i starts (e.g. to prepare its folder), `on_done(i, status)`
/// as soon as it exits (status as from waitpid), so no finished job is lost to an interruption.
/// Returns false if it was interrupted. Throws IoError if a child cannot be started.
bool RunChildren(const std::vector<ChildJob>& jobs, int parallel,
                 const std::function<void(std::size_t)>& on_start,
                 const std::function<void(std::size_t, int)>& on_done);

}  // namespace wbmppi::app
