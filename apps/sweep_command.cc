// `wbmppi sweep`: a grid of config overrides x seeds, each run as its own `wbmppi run` process,
// resumable, with one CSV row per run, on this machine or as one Slurm job array; or the same runs
// as a job list for another scheduler.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <map>
#include <nlohmann/json.hpp>
#include <thread>

#include "child_process.h"
#include "commands.h"
#include "process_pool.h"
#include "progress_line.h"
#include "slurm_array.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/sweep/sweep_spec.h"

namespace wbmppi::app {

namespace {

namespace fs = std::filesystem;

std::vector<std::string> RunArgs(const SweepRun& r, const fs::path& dir) {
  std::vector<std::string> a = {"run",       r.config, "--seed", std::to_string(r.seed),
                                "--threads", "1",      "--out",  dir.string(),
                                "--quiet"};
  for (const auto& s : r.sets) {
    a.push_back("--set");
    a.push_back(s);
  }
  return a;
}

// A finished run has a summary of a run that was not interrupted.
bool Finished(const fs::path& dir, nlohmann::json* summary) {
  std::ifstream in(dir / "summary.json");
  if (!in) return false;
  try {
    *summary = nlohmann::json::parse(in);
  } catch (const std::exception&) {
    return false;
  }
  return !summary->value("interrupted", false);
}

std::string Quote(const std::string& s) {
  std::string q = "'";
  for (char c : s) q += c == '\'' ? std::string("'\\''") : std::string(1, c);
  return q + "'";
}

std::string CsvCell(const std::string& s) {
  if (s.find_first_of(",\"\n") == std::string::npos) return s;
  std::string q = "\"";
  for (char c : s) q += c == '"' ? std::string("\"\"") : std::string(1, c);
  return q + "\"";
}

// Rewrites results.csv (atomically) from every finished run.
int WriteCsv(const SweepSpec& spec, const std::vector<SweepRun>& runs, const fs::path& out) {
  const fs::path tmp = out / "results.csv.tmp";
  std::ofstream csv(tmp);
  const bool tasks = spec.configs.size() > 1;
  if (tasks) csv << "task,";
  if (!spec.variants.empty()) csv << "variant,";
  if (!spec.levels.empty()) csv << "level,";
  for (const auto& [key, values] : spec.grid) csv << key << ",";
  csv << "seed,plant,cost,success,fell,planning_ms_mean,time_to_goal_s\n";
  int rows = 0;
  for (const SweepRun& r : runs) {
    nlohmann::json s;
    if (!Finished(out / "runs" / r.id, &s)) continue;
    if (tasks) csv << CsvCell(r.task) << ",";
    for (const auto& [key, value] : r.values) csv << CsvCell(value) << ",";
    csv << r.seed << "," << r.plant << "," << s.value("closed_loop_cost", 0.0) << ","
        << (s.value("success", false) ? 1 : 0) << "," << (s.value("fell", false) ? 1 : 0) << ","
        << s.value("planning_ms_mean", 0.0) << ",";
    if (s.contains("time_to_goal_s") && s["time_to_goal_s"].is_number())
      csv << s["time_to_goal_s"].get<double>();
    csv << "\n";
    ++rows;
  }
  csv.close();
  fs::rename(tmp, out / "results.csv");
  return rows;
}

void WriteMeta(const SweepSpec& spec, const fs::path& out) {
  nlohmann::ordered_json j;
  j["sweep"] = fs::absolute(spec.path).string();
  j["keys"] = nlohmann::json::array();
  nlohmann::ordered_json defaults;
  for (const auto& [key, values] : spec.grid) {
    j["keys"].push_back(key);
    for (const auto& [task, config] : spec.configs) defaults[key][task] = DefaultValue(config, key);
  }
  j["defaults"] = defaults;
  nlohmann::ordered_json variants;
  for (const auto& [name, sets] : spec.variants) variants[name] = sets;
  if (!spec.variants.empty()) j["variants"] = variants;
  nlohmann::ordered_json levels;
  for (const auto& [name, sets] : spec.levels) levels[name] = sets;
  if (!spec.levels.empty()) j["levels"] = levels;
  j["tasks"] = nlohmann::json::array();
  for (const auto& [task, config] : spec.configs) j["tasks"].push_back(task);
  j["seeds"] = spec.seeds;
  j["set"] = spec.sets;
  std::ofstream(out / "sweep.json") << j.dump(2) << "\n";
}

// The command line of run `r` as an array task: its folder made, its output in DIR/stdout.txt.
std::string TaskCommand(const SweepRun& r, const fs::path& dir) {
  std::string line = "mkdir -p " + Quote(dir.string()) + " && exec " + Quote(SelfPath());
  for (const std::string& a : RunArgs(r, dir)) line += ' ' + Quote(a);
  return line + " > " + Quote((dir / "stdout.txt").string()) + " 2>&1";
}

std::vector<std::string> SplitWords(const std::string& s) {
  std::vector<std::string> words;
  std::string w;
  for (char c : s) {
    if (std::isspace(static_cast<unsigned char>(c))) {
      if (!w.empty()) words.push_back(w);
      w.clear();
    } else {
      w += c;
    }
  }
  if (!w.empty()) words.push_back(w);
  return words;
}

}  // namespace

int SweepCommand(const SweepOptions& o) {
  const SweepSpec spec = LoadSweep(o.sweep);
  const std::vector<SweepRun> runs = ExpandSweep(spec);
  const fs::path out = o.out.empty()
                           ? fs::path("runs") / ("sweep-" + fs::path(o.sweep).stem().string())
                           : fs::path(o.out);
  fs::create_directories(out / "runs");
  WriteMeta(spec, out);

  if (!o.emit.empty()) {
    // One command per run, for GNU parallel / xargs -P, or a Slurm job array; finished runs are
    // left out. Rerun `wbmppi sweep` (without --emit) afterwards to collect results.csv.
    std::vector<std::string> lines;
    for (const SweepRun& r : runs) {
      nlohmann::json s;
      const fs::path dir = fs::absolute(out / "runs" / r.id);
      if (Finished(dir, &s)) continue;
      std::string line = Quote(SelfPath());
      for (const std::string& a : RunArgs(r, dir)) {
        line += ' ';
        line += Quote(a);
      }
      line += " > ";
      line += Quote(dir.string() + ".log");
      lines.push_back(line);
    }
    if (o.emit == "parallel") {
      for (const std::string& l : lines) std::printf("%s\n", l.c_str());
    } else if (o.emit == "slurm") {
      std::vector<std::string> directives = {"--job-name=wbmppi-sweep", "--cpus-per-task=1"};
      directives.insert(directives.end(), spec.slurm.begin(), spec.slurm.end());
      std::printf("%s", ArrayScript(lines, directives,
                                    std::to_string(lines.size()) + " runs of " + o.sweep +
                                        "; collect with: wbmppi sweep " + o.sweep + " --out " +
                                        out.string())
                            .c_str());
    } else {
      throw ConfigError("--emit '" + o.emit + "' is not one of: parallel, slurm");
    }
    return 0;
  }
  if (o.executor != "local" && o.executor != "slurm")
    throw ConfigError("--executor '" + o.executor + "' is not one of: local, slurm");

  std::vector<const SweepRun*> todo;
  for (const SweepRun& r : runs) {
    nlohmann::json s;
    if (!Finished(out / "runs" / r.id, &s)) todo.push_back(&r);
  }
  const int cores = static_cast<int>(std::max(1u, std::thread::hardware_concurrency()));
  const int jobs = o.jobs > 0 ? o.jobs : cores;
  std::fprintf(stderr, "wbmppi sweep %s: %zu runs, %zu finished before, %zu to run %s -> %s\n",
               o.sweep.c_str(), runs.size(), runs.size() - todo.size(), todo.size(),
               o.executor == "slurm" ? "as one Slurm job array"
                                     : ("on " + std::to_string(jobs) + " jobs").c_str(),
               out.c_str());
  ProgressLine line(todo.size(), "runs");
  Progress progress;
  std::vector<std::string> failures;
  auto finished = [&](std::size_t i) {
    nlohmann::json s;
    return Finished(out / "runs" / todo[i]->id, &s);
  };
  auto ended = [&](std::size_t i, bool ok, const std::string& how) {
    ++progress.done;
    if (!ok) {
      ++progress.failed;
      failures.push_back((out / "runs" / todo[i]->id).string() + " (" + how + ")");
    }
    WriteCsv(spec, runs, out);
  };
  bool completed = true;
  if (o.executor == "slurm") {
    // Each unfinished run's folder is cleared here, before the array starts (the nodes share it).
    std::vector<std::string> commands;
    for (const SweepRun* r : todo) {
      const fs::path dir = fs::absolute(out / "runs" / r->id);
      fs::remove_all(dir);
      commands.push_back(TaskCommand(*r, dir));
    }
    SlurmArrayOptions so;
    so.sbatch_args = spec.slurm;
    for (const std::string& a : SplitWords(o.slurm_args)) so.sbatch_args.push_back(a);
    so.job_name = "wbmppi-sweep-" + fs::path(o.sweep).stem().string();
    so.work = fs::absolute(out / "slurm");
    so.poll_s = o.poll_s;
    completed = RunSlurmArray(
        commands, so, finished,
        [&](std::size_t i, const TaskEnd& e) {
          ended(i, e.finished,
                "Slurm task " + std::to_string(i) + " ended " +
                    (e.state.empty() ? std::string("unlisted") : e.state) + ", run unfinished");
        },
        &line);
  } else {
    std::vector<ChildJob> children;
    for (const SweepRun* r : todo) {
      const fs::path dir = out / "runs" / r->id;
      children.push_back({RunArgs(*r, dir), (dir / "stdout.txt").string()});
    }
    auto start = [&](std::size_t i) {
      const fs::path dir = out / "runs" / todo[i]->id;
      fs::remove_all(dir);
      fs::create_directories(dir);
      ++progress.running;
      line.Update(progress);
    };
    auto finish = [&](std::size_t i, int status) {
      --progress.running;
      const bool ok = finished(i);
      ended(i, ok,
            WIFEXITED(status) ? "exit code " + std::to_string(WEXITSTATUS(status))
                              : "signal " + std::to_string(WTERMSIG(status)));
      line.Update(progress);
    };
    completed = RunChildren(children, jobs, start, finish);
    line.Finish();
  }
  const int rows = WriteCsv(spec, runs, out);
  for (const std::string& f : failures) std::printf("failed: %s\n", f.c_str());
  std::printf("sweep: %d/%zu runs finished (%zu failed this time)  results: %s\n", rows,
              runs.size(), failures.size(), (out / "results.csv").c_str());
  if (!completed) return 130;
  return rows == static_cast<int>(runs.size()) ? 0 : 1;
}

}  // namespace wbmppi::app
