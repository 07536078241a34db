// `wbmppi control`, `wbmppi sim-robot` (the two nodes of the LCM robot bridge) and `wbmppi send`.
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <csignal>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <lcm/lcm-cpp.hpp>
#include <memory>

#include "commands.h"
#include "wbmppi/bridge/controller_node.h"
#include "wbmppi/bridge/messages.h"
#include "wbmppi/bridge/sim_robot_node.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/config/run_config.h"

namespace wbmppi::app {

namespace {

std::atomic<bool> g_stop{false};
void OnSignal(int) { g_stop.store(true); }

// Where the node's messages go, for its first line.
std::string Where(const BridgeConfig& b) {
  if (b.transport == TransportKind::kLcm) return "LCM " + b.url;
  if (b.transport == TransportKind::kRos1) {
    const Ros1Config& r = b.ros1;
    std::string where = "ROS 1 master ";
    where += r.master_uri.empty() ? "$ROS_MASTER_URI" : r.master_uri;
    if (r.profile == Ros1Profile::kRosControl)
      return where + " (ros_control, " + r.joint_states_topic + " + " + r.imu_topic + " / " +
             r.commands_topic + ")";
    return where + " (unitree_legged, " + r.low_state_topic + " / " + r.low_cmd_topic + ")";
  }
  std::string where = "DDS domain " + std::to_string(b.dds.domain_id) + " (";
  for (const auto& [name, profile] : DdsProfileNames())
    if (profile == b.dds.profile) where.append(name).append(", ");
  if (b.dds.profile == DdsProfile::kRos2Control)
    where.append(b.dds.joint_states_topic + " + " + b.dds.imu_topic + " / " + b.dds.commands_topic);
  else
    where.append(b.dds.lowstate_topic + " / " + b.dds.lowcmd_topic);
  return where.append(")");
}

std::filesystem::path PrepareOut(const NodeOptions& o, const char* suffix, RunConfig* config) {
  namespace fs = std::filesystem;
  std::vector<std::string> sets = o.sets;
  if (o.seed) sets.push_back("planner.seed=" + std::to_string(*o.seed));
  if (o.duration) sets.push_back("run.duration_s=" + std::to_string(*o.duration));
  if (o.threads) sets.push_back("planner.threads=" + std::to_string(*o.threads));
  if (!o.url.empty()) sets.push_back("bridge.url=" + o.url);
  if (!o.transport.empty()) sets.push_back("bridge.transport=" + o.transport);
  if (!o.profile.empty()) sets.push_back("bridge.dds.profile=" + o.profile);
  *config = LoadRunConfig(o.config, sets);
  const fs::path out = o.out.empty()
                           ? fs::path("runs") / (fs::path(o.config).stem().string() + suffix)
                           : fs::path(o.out);
  std::error_code ec;
  fs::create_directories(out, ec);
  if (ec) throw IoError("cannot create output folder '" + out.string() + "': " + ec.message());
  std::ofstream(out / "config.yaml") << ToYaml(*config);
  std::signal(SIGINT, OnSignal);
  std::signal(SIGTERM, OnSignal);
  return out;
}

void Write(const std::filesystem::path& path, const std::string& text) {
  std::ofstream f(path);
  f << text;
  if (!f.good()) throw IoError("cannot write '" + path.string() + "'");
}

// Builds a node; a model-dependent config error (names, sizes, gains) names the config file.
template <class Node>
std::unique_ptr<Node> MakeNode(const NodeOptions& o, const RunConfig& config) {
  try {
    return std::make_unique<Node>(config);
  } catch (const ConfigError& e) {
    throw ConfigError(o.config + ": " + e.what());
  }
}

}  // namespace

int ControlCommand(const NodeOptions& o) {
  RunConfig config;
  const auto out = PrepareOut(o, "-control", &config);
  std::unique_ptr<ControllerNode> made = MakeNode<ControllerNode>(o, config);
  ControllerNode& node = *made;
  std::fprintf(stderr, "wbmppi control %s on %s -> %s\n", o.config.c_str(),
               Where(config.bridge).c_str(), out.c_str());
  RunLog log((out / "log.csv").string(), node.model(), false);
  const ControllerReport r = node.Run(&g_stop, (out / "transitions.csv").string(), &log);
  Write(out / "controller.json", ToJson(r));
  if (r.summary) {
    Write(out / "summary.json", ToJson(*r.summary));
    std::printf("estimated: %s\n", ToText(*r.summary).c_str());
  }
  std::printf(
      "controller: final mode %s, %ld iterations at %.1f Hz (%ld overruns), %ld targets, "
      "%ld messages rejected\n",
      ModeName(r.final_mode), r.iterations, r.planning_rate_hz, r.overruns, r.targets_published,
      r.rejected());
  return r.interrupted ? 130 : 0;
}

int SimRobotCommand(const NodeOptions& o) {
  RunConfig config;
  const auto out = PrepareOut(o, "-robot", &config);
  std::unique_ptr<SimRobotNode> made = MakeNode<SimRobotNode>(o, config);
  SimRobotNode& node = *made;
  RunLog log((out / "log.csv").string(), node.plant_model(), false);
  std::fprintf(stderr, "wbmppi sim-robot %s on %s -> %s\n", o.config.c_str(),
               Where(config.bridge).c_str(), out.c_str());
  const bool tty = !o.quiet && isatty(STDERR_FILENO);
  double last = -1;
  auto progress = [&](const Progress& p) {
    if (!tty || p.time - last < 0.1) return;
    last = p.time;
    std::fprintf(stderr, "\r  t %5.2f / %.2f s   phase %d/%d   to goal %.2f m   ", p.time,
                 config.run.duration_s, p.phase + 1, p.phases, p.distance);
  };
  RobotReport report;
  const RunSummary s = node.Run(&log, progress, &g_stop, &report);
  if (tty) std::fprintf(stderr, "\n");
  Write(out / "summary.json", ToJson(s));
  Write(out / "robot.json", ToJson(report));
  std::printf("%s  robot: %ld targets (%ld rejected), watchdog %s\n", ToText(s).c_str(),
              report.targets_received, report.targets_rejected,
              report.watchdog_trip_s ? "tripped" : "ok");
  if (report.no_controller) {
    std::fprintf(stderr, "error: no controller targets within bridge.robot.wait_timeout_s\n");
    return 3;
  }
  return s.interrupted ? 130 : 0;
}

}  // namespace wbmppi::app

namespace wbmppi::app {

int SendCommand(const NodeOptions& o, const std::string& what) {
  OperatorCommand command;
  if (!ParseOperatorCommand(what, &command))
    throw ConfigError("command '" + what + "' is not one of: damp, stop, resume");
  // The controller's config gives the transport and its settings; without one, the defaults.
  std::vector<std::string> sets = o.sets;
  if (!o.transport.empty()) sets.push_back("bridge.transport=" + o.transport);
  if (!o.url.empty()) sets.push_back("bridge.url=" + o.url);
  BridgeConfig bridge;
  if (!o.config.empty()) {
    bridge = LoadRunConfig(o.config, sets).bridge;
  } else {
    if (!o.sets.empty()) throw ConfigError("--set needs --config (the controller's config)");
    if (!o.transport.empty()) {
      bridge.transport = TransportKind::kLcm;
      bool known = false;
      for (const auto& [name, kind] : TransportKindNames())
        if (o.transport == name) bridge.transport = kind, known = true;
      if (!known) throw ConfigError("--transport '" + o.transport + "': not one of lcm, dds, ros1");
    }
    if (!o.url.empty()) bridge.url = o.url;
  }
  SendOperatorCommand(bridge, command, 5.0);
  std::printf("sent '%s' over %s\n", what.c_str(), Where(bridge).c_str());
  return 0;
}

}  // namespace wbmppi::app
