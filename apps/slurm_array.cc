#include "slurm_array.h"

#include <signal.h>

#include <atomic>
#include <chrono>
#include <cstdio>
#include <fstream>
#include <sstream>
#include <thread>

#include "child_process.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi::app {

namespace {

namespace fs = std::filesystem;

std::atomic<bool> g_interrupted{false};

void OnSignal(int) { g_interrupted.store(true); }

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string Trimmed(const std::string& s) {
  const auto b = s.find_first_not_of(" \t\r\n");
  if (b == std::string::npos) return "";
  return s.substr(b, s.find_last_not_of(" \t\r\n") - b + 1);
}

// Sleeps `s` seconds, in slices, returning early on SIGINT/SIGTERM unless `cancelled` already.
void Nap(double s, bool cancelled) {
  const auto until = std::chrono::steady_clock::now() + std::chrono::duration<double>(s);
  while ((cancelled || !g_interrupted) && std::chrono::steady_clock::now() < until)
    std::this_thread::sleep_for(std::chrono::milliseconds(50));
}

// squeue of one job: (ok, states); ok is false when squeue failed for another reason than the
// job being unknown to the controller (an unknown job has no tasks left: states stays empty).
bool Squeue(const std::string& job, bool all_states, std::map<std::size_t, std::string>* states,
            std::string* error) {
  std::vector<std::string> cmd = {"squeue", "-h", "-r", "-j", job, "-o", "%K|%T"};
  if (all_states) cmd.insert(cmd.end(), {"-t", "all"});
  std::string out;
  const int status = Capture(cmd, &out);
  states->clear();
  if (status == 0) {
    *states = ParseSqueue(out);
    return true;
  }
  if (out.find("Invalid job id") != std::string::npos) return true;
  *error = status < 0 ? "cannot run squeue (is Slurm's client installed?)" : Trimmed(out);
  return false;
}

// Refuses to submit while a job of an earlier submission still has active tasks.
void CheckNoActiveJob(const fs::path& job_file) {
  std::ifstream in(job_file);
  std::string job;
  while (std::getline(in, job)) {
    job = Trimmed(job);
    if (job.empty()) continue;
    std::map<std::size_t, std::string> states;
    std::string error;
    if (!Squeue(job, false, &states, &error))
      continue;  // cannot tell; sbatch will say if Slurm is down
    std::size_t active = 0;
    for (const auto& [i, state] : states) active += ActiveState(state);
    if (active > 0)
      throw ConfigError("job array " + job + " of an earlier submission (" + job_file.string() +
                        ") still has " + std::to_string(active) +
                        " tasks queued or running; wait for it to end or cancel it (scancel " +
                        job + "), then run this again");
  }
}

}  // namespace

std::string ArrayScript(const std::vector<std::string>& commands,
                        const std::vector<std::string>& directives, const std::string& comment) {
  std::ostringstream s;
  s << "#!/bin/bash\n";
  for (const std::string& d : directives) s << "#SBATCH " << d << "\n";
  s << "#SBATCH --array=0-" << (commands.empty() ? 0 : commands.size() - 1) << "\n";
  s << "# " << comment << "\nset -e\nRUNS=(\n";
  for (const std::string& c : commands) s << "  " << Quote(c) << "\n";
  s << ")\neval \"${RUNS[$SLURM_ARRAY_TASK_ID]}\"\n";
  return s.str();
}

std::map<std::size_t, std::string> ParseSqueue(const std::string& text) {
  std::map<std::size_t, std::string> states;
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = Trimmed(line);
    const auto bar = line.find('|');
    if (bar == std::string::npos || bar == 0 || bar + 1 == line.size()) continue;
    const std::string index = line.substr(0, bar), state = line.substr(bar + 1);
    if (index.find_first_not_of("0123456789") != std::string::npos) continue;
    if (state.find_first_not_of("ABCDEFGHIJKLMNOPQRSTUVWXYZ_") != std::string::npos) continue;
    states[std::stoul(index)] = state;
  }
  return states;
}

bool ActiveState(const std::string& s) {
  for (const char* a :
       {"PENDING", "CONFIGURING", "RUNNING", "COMPLETING", "SUSPENDED", "REQUEUED", "REQUEUE_HOLD",
        "REQUEUE_FED", "RESIZING", "SIGNALING", "STAGE_OUT", "RESV_DEL_HOLD", "STOPPED"})
    if (s == a) return true;
  return false;
}

std::string ParseJobId(const std::string& text) {
  std::istringstream in(text);
  std::string line;
  while (std::getline(in, line)) {
    line = Trimmed(line.substr(0, line.find(';')));
    if (!line.empty() && line.find_first_not_of("0123456789") == std::string::npos) return line;
  }
  return "";
}

bool RunSlurmArray(const std::vector<std::string>& commands, const SlurmArrayOptions& o,
                   const std::function<bool(std::size_t)>& finished,
                   const std::function<void(std::size_t, const TaskEnd&)>& on_end,
                   ProgressLine* progress) {
  if (commands.empty()) return true;
  fs::create_directories(o.work);
  const fs::path job_file = o.work / "job";
  CheckNoActiveJob(job_file);

  // The script, numbered by submission so that earlier ones stay readable.
  int submission = 1;
  while (fs::exists(o.work / ("array-" + std::to_string(submission) + ".sh"))) ++submission;
  const fs::path script = o.work / ("array-" + std::to_string(submission) + ".sh");
  std::ofstream(script) << ArrayScript(commands, {"--cpus-per-task=1"},
                                       std::to_string(commands.size()) + " tasks of " + o.job_name);
  std::vector<std::string> sbatch = {"sbatch", "--parsable", "--job-name=" + o.job_name,
                                     "--output=" + (o.work / "%A_%a.out").string()};
  sbatch.insert(sbatch.end(), o.sbatch_args.begin(), o.sbatch_args.end());
  sbatch.push_back(script.string());
  std::string out;
  const int status = Capture(sbatch, &out);
  const std::string job = ParseJobId(out);
  if (status != 0 || job.empty())
    throw IoError(status < 0 ? "cannot run sbatch (is Slurm's client installed?)"
                             : "sbatch failed: " + Trimmed(out));
  std::ofstream(job_file, std::ios::app) << job << "\n";
  std::fprintf(stderr, "submitted %zu runs as job array %s (script %s, Slurm output %s)\n",
               commands.size(), job.c_str(), script.c_str(),
               (o.work / (job + "_<task>.out")).c_str());

  g_interrupted.store(false);
  struct sigaction sa = {};
  sa.sa_handler = OnSignal;
  sigemptyset(&sa.sa_mask);
  struct sigaction old_int = {}, old_term = {};
  sigaction(SIGINT, &sa, &old_int);
  sigaction(SIGTERM, &sa, &old_term);

  const std::size_t n = commands.size();
  std::vector<bool> ended(n, false);
  std::vector<int> unfinished_polls(n, 0);
  std::vector<std::string> last_state(n);
  Progress p;
  bool cancelled = false;
  auto failing_since = std::chrono::steady_clock::time_point{};
  bool failing = false;
  const auto cancel_deadline = [] {
    return std::chrono::steady_clock::now() + std::chrono::seconds(30);
  };
  std::chrono::steady_clock::time_point give_up{};
  while (p.done < n) {
    if (g_interrupted && !cancelled) {
      std::string ignored;
      Capture({"scancel", job}, &ignored);
      std::fprintf(stderr, "\ninterrupted: cancelled job array %s; finished runs are kept\n",
                   job.c_str());
      cancelled = true;
      give_up = cancel_deadline();
    }
    if (cancelled && std::chrono::steady_clock::now() > give_up) break;
    std::map<std::size_t, std::string> states;
    std::string error;
    if (!Squeue(job, true, &states, &error)) {
      const auto now = std::chrono::steady_clock::now();
      if (!failing) {
        failing = true;
        failing_since = now;
        std::fprintf(stderr, "\nsqueue failed (%s); retrying\n", error.c_str());
      } else if (std::chrono::duration<double>(now - failing_since).count() > o.lost_s) {
        sigaction(SIGINT, &old_int, nullptr);
        sigaction(SIGTERM, &old_term, nullptr);
        throw IoError("squeue kept failing for " + Duration(o.lost_s) + " (" + error +
                      "); job array " + job + " may still run: rerun the sweep to collect it");
      }
      Nap(o.poll_s, cancelled);
      continue;
    }
    failing = false;
    p.running = p.queued = 0;
    for (std::size_t i = 0; i < n; ++i) {
      if (ended[i]) continue;
      const auto it = states.find(i);
      if (it != states.end()) last_state[i] = it->second;
      const bool active = it != states.end() && ActiveState(it->second);
      const bool done = finished(i);
      // An unfinished task that left the active states is failed once a second poll agrees.
      if (done || (!active && ++unfinished_polls[i] >= 2)) {
        ended[i] = true;
        ++p.done;
        if (!done) ++p.failed;
        on_end(i, {done, last_state[i]});
        continue;
      }
      if (active) unfinished_polls[i] = 0;
      if (active && it->second == "PENDING")
        ++p.queued;
      else
        ++p.running;
    }
    progress->Update(p);
    if (p.done < n) Nap(o.poll_s, cancelled);
  }
  progress->Finish();
  sigaction(SIGINT, &old_int, nullptr);
  sigaction(SIGTERM, &old_term, nullptr);
  return !cancelled;
}

}  // namespace wbmppi::app
