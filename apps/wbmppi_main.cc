// The `wbmppi` command: subcommands call into the library.
#include <unistd.h>

#include <CLI/CLI.hpp>
#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <optional>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/sim/sync_runner.h"

namespace {

std::atomic<bool> g_stop{false};

void OnSignal(int) { g_stop.store(true); }

std::string DefaultOutDir(const std::string& config) {
  char stamp[32];
  const std::time_t now = std::time(nullptr);
  std::strftime(stamp, sizeof(stamp), "%Y%m%d-%H%M%S", std::localtime(&now));
  return "runs/" + std::filesystem::path(config).stem().string() + "-" + stamp;
}

void WriteFile(const std::filesystem::path& path, const std::string& text) {
  std::ofstream out(path);
  out << text;
  if (!out.good()) throw wbmppi::ConfigError("cannot write '" + path.string() + "'");
}

struct RunOptions {
  std::string config;
  std::vector<std::string> sets;
  std::optional<std::uint64_t> seed;
  std::optional<double> duration;
  std::optional<int> threads;
  std::string out;
  bool quiet = false;
};

int Run(const RunOptions& o) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets = o.sets;
  if (o.seed) sets.push_back("planner.seed=" + std::to_string(*o.seed));
  if (o.duration) sets.push_back("run.duration_s=" + std::to_string(*o.duration));
  if (o.threads) sets.push_back("planner.threads=" + std::to_string(*o.threads));
  const wbmppi::RunConfig config = wbmppi::LoadRunConfig(o.config, sets);
  wbmppi::SyncRunner runner(config);

  const fs::path out = o.out.empty() ? DefaultOutDir(o.config) : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    throw wbmppi::ConfigError("cannot create output folder '" + out.string() +
                              "': " + ec.message());
  WriteFile(out / "config.yaml", wbmppi::ToYaml(config));
  wbmppi::RunLog log((out / "log.csv").string(), runner.plant_model());

  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  double last = -1;
  auto progress = [&](const wbmppi::Progress& p) {
    if (!tty || p.time - last < 0.1) return;
    last = p.time;
    std::fprintf(stderr, "\r  t %5.2f / %.2f s   phase %d/%d   to goal %.2f m   plan %.1f ms   ",
                 p.time, config.run.duration_s, p.phase + 1, p.phases, p.distance, p.planning_ms);
  };
  std::fprintf(stderr, "wbmppi run %s -> %s (%d thread(s), seed %llu)\n", o.config.c_str(),
               out.c_str(), runner.planner().threads(),
               static_cast<unsigned long long>(config.planner.seed));
  const wbmppi::RunSummary summary = runner.Run(&log, progress, &g_stop);
  if (tty) std::fprintf(stderr, "\n");
  WriteFile(out / "summary.json", wbmppi::ToJson(summary));
  std::printf("%s  log: %s\n", wbmppi::ToText(summary).c_str(), (out / "log.csv").c_str());
  return summary.interrupted ? 130 : 0;
}

}  // namespace

int main(int argc, char** argv) {
  CLI::App app{"wbmppi: whole-body MPPI for legged robots on MuJoCo"};
  app.require_subcommand(1);
  RunOptions run;
  CLI::App* run_cmd = app.add_subcommand("run", "run a task in closed loop (synchronous mode)");
  run_cmd->add_option("config", run.config, "task config (YAML)")->required();
  run_cmd->add_option("--set", run.sets, "override a field: key.path=value (repeatable)");
  run_cmd->add_option("--seed", run.seed, "planner seed (planner.seed)");
  run_cmd->add_option("--duration", run.duration, "simulated seconds (run.duration_s)");
  run_cmd->add_option("--threads", run.threads, "rollout threads (planner.threads), 0 = all cores");
  run_cmd->add_option("--out", run.out, "output folder (default runs/<config>-<time>)");
  run_cmd->add_flag("--quiet", run.quiet, "no progress line");
  CLI11_PARSE(app, argc, argv);
  try {
    if (run_cmd->parsed()) return Run(run);
  } catch (const wbmppi::ConfigError& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 2;
  } catch (const std::exception& e) {
    std::fprintf(stderr, "error: %s\n", e.what());
    return 1;
  }
  return 0;
}
