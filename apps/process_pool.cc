#include "process_pool.h"

#include <sys/wait.h>

#include <atomic>
#include <cerrno>
#include <csignal>
#include <map>

#include "child_process.h"

namespace wbmppi::app {

namespace {

std::atomic<bool> g_interrupted{false};

void OnSignal(int) { g_interrupted.store(true); }

}  // namespace

bool RunChildren(const std::vector<ChildJob>& jobs, int parallel,
                 const std::function<void(std::size_t)>& on_start,
                 const std::function<void(std::size_t, int)>& on_done) {
  g_interrupted.store(false);
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;  // no SA_RESTART: waitpid returns EINTR on a signal
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int = {}, old_term = {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);
  std::map<pid_t, std::size_t> running;
  std::size_t next = 0;
  bool forwarded = false;
  while (true) {
    while (!g_interrupted && next < jobs.size() && static_cast<int>(running.size()) < parallel) {
      if (on_start) on_start(next);
      running[SpawnSelf(jobs[next].args, jobs[next].log)] = next;
      ++next;
    }
    if (running.empty()) break;
    if (g_interrupted && !forwarded) {
      for (const auto& [pid, i] : running) kill(pid, SIGTERM);
      forwarded = true;
    }
    int status = 0;
    const pid_t pid = waitpid(-1, &status, 0);
    if (pid < 0) {
      if (errno == EINTR) continue;
      break;
    }
    auto it = running.find(pid);
    if (it == running.end()) continue;
    const std::size_t i = it->second;
    running.erase(it);
    if (on_done) on_done(i, status);
  }
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return !g_interrupted.load();
}

}  // namespace wbmppi::app
