// `wbmppi plot`: figures of sweep results, drawn by scripts/plot_sweep.py with Debian's matplotlib.
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <string>
#include <vector>

#include "commands.h"
#include "data_dir.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi::app {

int PlotCommand(const PlotOptions& o) {
  namespace fs = std::filesystem;
  const fs::path script = fs::path(DataDir()) / "scripts" / "plot_sweep.py";
  const char* python = "/usr/bin/python3";  // Debian's, where python3-matplotlib lives
  if (!fs::exists(script)) throw IoError("plot: '" + script.string() + "' not found");
  if (!fs::exists(python)) throw IoError("plot: /usr/bin/python3 not found (scripts/setup.sh)");
  for (const std::string& csv : o.csvs)
    if (!fs::exists(csv)) throw IoError("plot: '" + csv + "' not found");
  std::vector<std::string> args = {python, script.string(), "--out", o.out};
  args.insert(args.end(), o.csvs.begin(), o.csvs.end());
  std::vector<char*> argv;
  for (auto& a : args) argv.push_back(a.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    execv(python, argv.data());
    _exit(127);
  }
  int status = 0;
  waitpid(pid, &status, 0);
  return WIFEXITED(status) ? WEXITSTATUS(status) : 1;
}

}  // namespace wbmppi::app
