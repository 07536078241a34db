// `wbmppi run`: one closed-loop run in synchronous mode, with config, log and summary on disk.
#include <unistd.h>

#include <atomic>
#include <csignal>
#include <cstdio>
#include <ctime>
#include <filesystem>
#include <fstream>
#include <memory>

#include "commands.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/realtime_runner.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/render/run_video.h"

namespace wbmppi::app {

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
  if (!out.good()) throw wbmppi::IoError("cannot write '" + path.string() + "'");
}

}  // namespace

int RunCommand(const RunOptions& o) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets = o.sets;
  if (o.seed) sets.push_back("planner.seed=" + std::to_string(*o.seed));
  if (o.duration) sets.push_back("run.duration_s=" + std::to_string(*o.duration));
  if (o.threads) sets.push_back("planner.threads=" + std::to_string(*o.threads));
  if (o.realtime) sets.push_back("run.realtime=true");
  const wbmppi::RunConfig config = wbmppi::LoadRunConfig(o.config, sets);
  std::unique_ptr<wbmppi::SyncRunner> sync;
  std::unique_ptr<wbmppi::RealtimeRunner> realtime;
  try {  // model-dependent checks (names, sizes, what the robot supports): name the config file
    if (config.run.realtime)
      realtime = std::make_unique<wbmppi::RealtimeRunner>(config);
    else
      sync = std::make_unique<wbmppi::SyncRunner>(config);
  } catch (const wbmppi::ConfigError& e) {
    throw wbmppi::ConfigError(o.config + ": " + e.what());
  }
  const mjModel* plant_model = realtime ? realtime->plant_model() : sync->plant_model();
  const int threads = realtime ? realtime->threads() : sync->planner().threads();

  const fs::path out = o.out.empty() ? DefaultOutDir(o.config) : o.out;
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec)
    throw wbmppi::IoError("cannot create output folder '" + out.string() + "': " + ec.message());
  WriteFile(out / "config.yaml", wbmppi::ToYaml(config));
  wbmppi::RunLog log((out / "log.csv").string(), plant_model, config.estimator.enabled,
                     config.plant.perturb.actuation_delay_s > 0, wbmppi::LogExtraColumns(config));

  std::unique_ptr<wbmppi::VideoRecorder> video;
  if (!o.video.empty()) {
    video = std::make_unique<wbmppi::VideoRecorder>(
        config, log.header(), o.video, (out / "frames.txt").string(),
        config.run.realtime && config.video.defer_in_realtime);
    log.set_observer([&video](const std::string& line) { video->Push(line); });
  }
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
  std::fprintf(stderr, "wbmppi run %s -> %s (%s, %d thread(s), seed %llu)\n", o.config.c_str(),
               out.c_str(), realtime ? "real time" : "synchronous", threads,
               static_cast<unsigned long long>(config.planner.seed));
  const wbmppi::RunSummary summary =
      realtime ? realtime->Run(&log, progress, &g_stop) : sync->Run(&log, progress, &g_stop);
  if (tty) std::fprintf(stderr, "\n");
  WriteFile(out / "summary.json", wbmppi::ToJson(summary));
  std::printf("%s  log: %s\n", wbmppi::ToText(summary).c_str(), (out / "log.csv").c_str());
  if (video) {
    log.set_observer(nullptr);
    const long frames = video->Finish();
    if (!video->error().empty()) throw wbmppi::IoError("video: " + video->error());
    std::printf("video: %s (%ld frames)\n", o.video.c_str(), frames);
  }
  return summary.interrupted ? 130 : 0;
}

int RenderCommand(const std::string& run_dir, const std::string& video,
                  const std::vector<std::string>& sets) {
  const long frames = wbmppi::RenderRun(
      run_dir, video, (std::filesystem::path(run_dir) / "frames.txt").string() + ".render", sets);
  std::printf("video: %s (%ld frames; hashes in %s/frames.txt.render)\n", video.c_str(), frames,
              run_dir.c_str());
  return 0;
}

}  // namespace wbmppi::app
