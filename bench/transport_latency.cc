// Transport latency: a state sent by the robot's end → the controller's answer back at the robot,
// at 500 Hz, over LCM or DDS (both ends in this process, one thread each) or ROS 1 (the
// controller's end in a child process: roscpp has one node per process, and between nodes of one
// process it would skip TCP). The controller answers every state at once (no planning), so this is
// what the transport adds to a control step: a state's trip out plus the targets' trip back.
// Prints p50 / p99 / max [us]. Arguments: lcm, dds or ros1, then seconds. Run it inside a private
// network namespace whose loopback is up with multicast routed on it, with a ROS master there for
// ros1 (docs/DEPLOY.md, Latency), so that nothing leaves this host.
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <algorithm>
#include <atomic>
#include <chrono>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <memory>
#include <string>
#include <thread>
#include <vector>

#include "wbmppi/bridge/transport.h"
#include "wbmppi/plant/mujoco_model.h"

namespace {

using Clock = std::chrono::steady_clock;
using namespace wbmppi;

struct Answerer : ControllerEvents {
  std::int64_t stamp = -1;
  void OnJoints(const SensorSample&, std::int64_t s) override { stamp = s; }
  void OnImu(const SensorSample&, std::int64_t) override {}
  void OnMocap(const SensorSample&, bool, std::int64_t) override {}
  void OnOperator(OperatorCommand) override {}
  void OnRejected(StateChannel, const char* field) override {
    std::fprintf(stderr, "rejected: %s\n", field);
  }
};

struct Receiver : RobotEvents {
  std::vector<std::int64_t> answered;
  void OnTargets(const PdCommand&, std::int64_t stamp) override { answered.push_back(stamp); }
  void OnTargetsRejected(const char* field) override {
    std::fprintf(stderr, "targets rejected: %s\n", field);
  }
  void OnStatus(const ControllerStatus&) override {}
};

}  // namespace

std::atomic<bool> g_done{false};
void OnTerm(int) { g_done = true; }

// The controller's end: answers every state until `done`.
void Answer(ControllerTransport& controller, const PdCommand& command,
            const std::atomic<bool>& done) {
  Answerer a;
  while (!done) {
    a.stamp = -1;
    controller.Poll(0.01, a);
    if (a.stamp >= 0) controller.SendTargets(command, a.stamp, 0);
  }
}

int main(int argc, char** argv) {
  const std::string kind = argc > 1 ? argv[1] : "";
  if (kind != "lcm" && kind != "dds" && kind != "ros1") {
    std::fprintf(stderr, "usage: transport_latency lcm|dds|ros1 [seconds, default 10]\n");
    return 2;
  }
  const double seconds = argc > 2 ? std::atof(argv[2]) : 10.0;
  BridgeConfig config;
  config.transport = kind == "dds"    ? TransportKind::kDds
                     : kind == "ros1" ? TransportKind::kRos1
                                      : TransportKind::kLcm;
  config.dds.interface = "lo";
  ModelPtr model = LoadModel(std::string(WBMPPI_SOURCE_DIR) + "/models/go2/flat_plant.xml", "go2");
  PdCommand command;
  for (int i = 0; i < model->nu; ++i) command.q_des[i] = model->key_ctrl[i];

  std::atomic<bool> done{false};
  std::thread answer;
  pid_t child = 0;
  if (config.transport == TransportKind::kRos1) {
    child = fork();
    if (child == 0) {
      signal(SIGTERM, OnTerm);
      auto controller = MakeControllerTransport(config, model.get());
      Answer(*controller, command, g_done);
      _exit(0);
    }
  }
  auto robot = MakeRobotTransport(config, model.get());
  std::unique_ptr<ControllerTransport> controller;
  if (!child) {
    controller = MakeControllerTransport(config, model.get());
    answer = std::thread([&] { Answer(*controller, command, done); });
  }

  SensorSample s;
  for (int i = 0; i < model->nu; ++i) s.q[i] = model->key_qpos[7 + i];
  const double quat[4] = {1, 0, 0, 0};
  const double tau[kMaxJoints] = {};
  s.accel = {0, 0, 9.81};
  Receiver r;
  std::vector<Clock::time_point> sent;
  std::vector<double> latency_us;
  const auto start = Clock::now();
  const int steps = static_cast<int>(seconds * 500);
  // Discovery, connection and first-message costs: the first second (ROS 1: three) not counted.
  const int warmup = config.transport == TransportKind::kRos1 ? 1500 : 500;
  for (int k = 0; k < steps + warmup; ++k) {
    const auto due = start + std::chrono::microseconds(2000 * k);
    std::this_thread::sleep_until(due);
    s.time = 0.002 * (k + 1);
    sent.push_back(Clock::now());
    robot->SendImu(s, quat, k);
    robot->SendJoints(s, tau, k);
    const auto until = due + std::chrono::microseconds(1900);
    while (Clock::now() < until) {
      r.answered.clear();
      robot->Poll(std::chrono::duration<double>(until - Clock::now()).count(), r);
      bool got = false;
      for (std::int64_t stamp : r.answered) {
        const int index = static_cast<int>(std::llround(stamp * 1e-6 / 0.002)) - 1;
        if (index == k && k >= warmup)
          latency_us.push_back(
              std::chrono::duration<double, std::micro>(Clock::now() - sent[index]).count());
        got |= index == k;
      }
      if (got) break;
    }
  }
  done = true;
  if (answer.joinable()) answer.join();
  if (child) {
    kill(child, SIGTERM);
    waitpid(child, nullptr, 0);
  }
  if (latency_us.empty()) {
    std::fprintf(stderr, "no answers arrived\n");
    return 1;
  }
  std::sort(latency_us.begin(), latency_us.end());
  auto at = [&](double p) {
    return latency_us[static_cast<std::size_t>(p * (latency_us.size() - 1))];
  };
  std::printf(
      "%s: %zu of %d states answered within the 2 ms step; state -> targets round trip "
      "p50 %.0f us, p99 %.0f us, max %.0f us\n",
      kind.c_str(), latency_us.size(), steps, at(0.5), at(0.99), latency_us.back());
  return 0;
}
