// `wbmppi eval`: K seeded trials of one config, run as parallel child processes of this executable.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <string>
#include <thread>
#include <vector>

#include "child_process.h"
#include "commands.h"
#include "process_pool.h"
#include "progress_line.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"

namespace wbmppi::app {

namespace {

namespace fs = std::filesystem;

struct Trial {
  std::uint64_t seed = 0;
  fs::path dir;
  pid_t pid = -1;
  int status = 0;
  bool done = false;
};

// `wbmppi run` for one trial, its output redirected to DIR/stdout.txt.
ChildJob Job(const EvalOptions& o, const Trial& t, int threads) {
  std::vector<std::string> args = {"run",       o.config,
                                   "--seed",    std::to_string(t.seed),
                                   "--threads", std::to_string(threads),
                                   "--out",     t.dir.string(),
                                   "--quiet"};
  for (const auto& s : o.sets) {
    args.push_back("--set");
    args.push_back(s);
  }
  return {args, (t.dir / "stdout.txt").string()};
}

nlohmann::ordered_json TrialResult(const Trial& t) {
  nlohmann::ordered_json j;
  j["seed"] = t.seed;
  j["dir"] = t.dir.string();
  if (!t.done) {  // never started (the evaluation was interrupted first)
    j["status"] = "not run";
    j["success"] = false;
    return j;
  }
  std::ifstream in(t.dir / "summary.json");
  const bool exited = WIFEXITED(t.status);
  j["exit_code"] = exited ? WEXITSTATUS(t.status) : -1;
  if (!exited) j["signal"] = WTERMSIG(t.status);
  if (!in.good()) {
    j["status"] = exited ? "failed (no summary)" : "crashed";
    j["success"] = false;
    return j;
  }
  try {
    j["summary"] = nlohmann::ordered_json::parse(in);
    j["success"] = j["summary"]["success"];
    j["status"] = exited && WEXITSTATUS(t.status) == 0 ? "ok" : "failed";
  } catch (const std::exception&) {
    j["status"] = "failed (unreadable summary)";
    j["success"] = false;
  }
  return j;
}

std::string Cell(const nlohmann::ordered_json& j, const char* key, const char* fmt) {
  if (!j.contains("summary") || !j["summary"].contains(key) || j["summary"][key].is_null())
    return "-";
  char buf[32];
  std::snprintf(buf, sizeof(buf), fmt, j["summary"][key].get<double>());
  return buf;
}

}  // namespace

int EvalCommand(const EvalOptions& o) {
  LoadRunConfig(o.config, o.sets);  // validate once, before starting anything
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  const int threads = std::max(1, cores / jobs);
  const fs::path out = o.out.empty()
                           ? fs::path("runs") / (fs::path(o.config).stem().string() + "-eval")
                           : fs::path(o.out);
  fs::create_directories(out);

  std::vector<Trial> trials(o.trials);
  for (int i = 0; i < o.trials; ++i) {
    trials[i].seed = o.seed0 + i;
    trials[i].dir = out / ("trial_" + std::to_string(trials[i].seed));
    fs::remove_all(trials[i].dir);
    fs::create_directories(trials[i].dir);
  }
  std::fprintf(stderr,
               "wbmppi eval %s: %d trials (seeds %llu..%llu), %d jobs x %d thread(s) -> %s\n",
               o.config.c_str(), o.trials, static_cast<unsigned long long>(o.seed0),
               static_cast<unsigned long long>(o.seed0 + o.trials - 1), jobs, threads, out.c_str());
  int finished = 0, successes = 0;
  std::vector<ChildJob> children;
  for (const Trial& t : trials) children.push_back(Job(o, t, threads));
  ProgressLine line(trials.size(), "trials");
  Progress progress;
  auto start = [&](std::size_t) {
    ++progress.running;
    line.Update(progress);
  };
  auto finish = [&](std::size_t i, int status) {
    Trial& t = trials[i];
    t.status = status;
    t.done = true;
    ++finished;
    const auto result = TrialResult(t);
    if (result["success"].get<bool>()) ++successes;
    --progress.running;
    ++progress.done;
    // failed: the trial did not end with a summary of an uninterrupted run (not: the task failed)
    if (result["status"] != "ok" && result["status"] != "failed") ++progress.failed;
    line.Update(progress);
  };
  const bool completed = RunChildren(children, jobs, start, finish);
  line.Finish();

  nlohmann::ordered_json eval;
  eval["config"] = o.config;
  eval["overrides"] = o.sets;
  eval["trials"] = o.trials;
  eval["finished"] = finished;
  eval["interrupted"] = !completed;
  eval["successes"] = successes;
  eval["success_rate"] = o.trials ? static_cast<double>(successes) / o.trials : 0.0;
  eval["per_trial"] = nlohmann::ordered_json::array();
  std::printf("%6s %8s %-24s %10s %10s %10s\n", "trial", "seed", "result", "time_s", "error_m",
              "box_err_m");
  for (int i = 0; i < o.trials; ++i) {
    const auto j = TrialResult(trials[i]);
    eval["per_trial"].push_back(j);
    std::string result = j["status"].get<std::string>();
    if (result == "ok" || result == "failed")
      result = j["success"].get<bool>() ? "success" : "failure";
    if (j.contains("summary") && j["summary"].value("fell", false)) result += " (fell)";
    std::printf("%6d %8llu %-24s %10s %10s %10s\n", i,
                static_cast<unsigned long long>(trials[i].seed), result.c_str(),
                Cell(j, "time_to_goal_s", "%.2f").c_str(),
                Cell(j, "final_position_error_m", "%.3f").c_str(),
                Cell(j, "box_min_error_m", "%.3f").c_str());
  }
  std::printf("successes: %d/%d (%.0f %%)   eval: %s\n", successes, o.trials,
              100.0 * eval["success_rate"].get<double>(), (out / "eval.json").c_str());
  std::ofstream(out / "eval.json") << eval.dump(2) << "\n";
  return completed ? 0 : 130;
}

}  // namespace wbmppi::app
