#pragma once
// A Slurm job array of shell commands, submitted with sbatch and watched with squeue until every
// task has ended (`wbmppi sweep --executor slurm`); the script format is also what
// `wbmppi sweep --emit slurm` prints.

#include <cstddef>
#include <filesystem>
#include <functional>
#include <map>
#include <string>
#include <vector>

#include "progress_line.h"

namespace wbmppi::app {

/// The job-array script: task i evaluates commands[i] (each a complete shell command line).
/// `directives` are #SBATCH lines' options (e.g. "--job-name=x"); `comment` a leading # line.
std::string ArrayScript(const std::vector<std::string>& commands,
                        const std::vector<std::string>& directives, const std::string& comment);

/// `squeue -h -r -o "%K|%T"` output as array index -> state (e.g. RUNNING, COMPLETED); lines of
/// another shape are skipped.
std::map<std::size_t, std::string> ParseSqueue(const std::string& text);

/// Whether a task in `state` may still run (pending, running, completing, suspended, requeued).
bool ActiveState(const std::string& state);

/// The job id in `sbatch --parsable` output ("123" or "123;cluster"); empty if there is none.
std::string ParseJobId(const std::string& text);

struct SlurmArrayOptions {
  std::vector<std::string>
      sbatch_args;  ///< extra sbatch options (the sweep file's, then --slurm-args)
  std::string job_name = "wbmppi";
  std::filesystem::path work;  ///< folder for the script, the job id and sbatch's own output
  double poll_s = 2.0;         ///< squeue period, s
  double lost_s = 300.0;       ///< squeue failing this long in a row gives up (IoError)
};

/// What became of one task.
struct TaskEnd {
  bool finished = false;  ///< its run finished (as `finished(i)` tells)
  std::string state;      ///< the last Slurm state seen (empty if never listed)
};

/// Submits `commands` as one array and watches it until every task has ended. `finished(i)` tells
/// whether task i's work is complete (it is asked after a task leaves squeue's active states, and
/// a task that ended unfinished is asked once more a poll later, for shared filesystems that show
/// files late); `on_end(i, end)` is called once per task as it ends; the progress line is updated
/// every poll. SIGINT or SIGTERM cancels the whole array (scancel) and returns false; ended tasks
/// were reported already. The job id is written to work/job (one line per submission); a job of an
/// earlier submission that is still active makes it throw ConfigError rather than run twice.
/// Throws IoError when sbatch fails (its message included) or squeue keeps failing.
bool RunSlurmArray(const std::vector<std::string>& commands, const SlurmArrayOptions& options,
                   const std::function<bool(std::size_t)>& finished,
                   const std::function<void(std::size_t, const TaskEnd&)>& on_end,
                   ProgressLine* progress);

}  // namespace wbmppi::app
