#pragma once
// What the two-process bridge tests share: spawning the controller and the simulated robot, waiting
// for them with a limit, reading their JSON reports, and a fixture that moves the test into a
// private network namespace (nothing reaches the host's interfaces).
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <chrono>
#include <cmath>
#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <functional>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <tuple>
#include <vector>

namespace bridge_pair {

namespace fs = std::filesystem;
using nlohmann::json;

// Starts `args` with stdout and stderr to `log`; returns the pid.
inline pid_t Spawn(const std::vector<std::string>& args, const fs::path& log) {
  const pid_t pid = fork();
  if (pid == 0) {
    const int fd = open(log.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(fd, 1);
    dup2(fd, 2);
    std::vector<char*> argv;
    for (const std::string& a : args) argv.push_back(const_cast<char*>(a.c_str()));
    argv.push_back(nullptr);
    execv(argv[0], argv.data());
    _exit(127);
  }
  return pid;
}

// Waits for pid up to limit_s, killing it after that; returns the exit status (or -signal).
inline int Wait(pid_t pid, double limit_s) {
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(limit_s);
  int status = 0;
  while (waitpid(pid, &status, WNOHANG) == 0) {
    if (std::chrono::steady_clock::now() > end) {
      kill(pid, SIGKILL);
      waitpid(pid, &status, 0);
      return -1000;
    }
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  return WIFEXITED(status) ? WEXITSTATUS(status) : -WTERMSIG(status);
}

inline json Read(const fs::path& p) {
  std::ifstream f(p);
  if (!f) return json();
  return json::parse(f);
}

// A log.csv: its column names and its rows (values by column).
struct Csv {
  std::vector<std::string> columns;
  std::vector<std::vector<double>> rows;
  int Column(const std::string& name) const {
    for (size_t i = 0; i < columns.size(); ++i)
      if (columns[i] == name) return static_cast<int>(i);
    return -1;
  }
};
inline Csv ReadCsv(const fs::path& path) {
  Csv csv;
  std::ifstream f(path);
  std::string line;
  if (!std::getline(f, line)) return csv;
  std::stringstream header(line);
  for (std::string cell; std::getline(header, cell, ',');) csv.columns.push_back(cell);
  while (std::getline(f, line)) {
    std::stringstream row(line);
    std::vector<double>& values = csv.rows.emplace_back();
    for (std::string cell; std::getline(row, cell, ',');) values.push_back(std::stod(cell));
  }
  return csv;
}

// The first `n` cells of a log.csv's last row (empty if it has fewer): time, phase, goal x y z,
// then the root's qpos x y z ...
inline std::vector<double> LastLogRow(const fs::path& log_csv, size_t n) {
  std::ifstream log(log_csv);
  std::string line, last;
  while (std::getline(log, line)) last = line;
  std::vector<double> v;
  std::stringstream row(last);
  for (std::string cell; std::getline(row, cell, ',') && v.size() < n;)
    v.push_back(std::stod(cell));
  if (v.size() < n) return {};
  return v;
}

// Where the robot ended (root x, y [m]) and the goal the log shows then (x, y [m]).
inline std::vector<double> FinalRootXY(const fs::path& log_csv) {
  const std::vector<double> v = LastLogRow(log_csv, 7);
  if (v.empty()) return {};
  return {v[5], v[6]};
}
inline std::vector<double> FinalGoalXY(const fs::path& log_csv) {
  const std::vector<double> v = LastLogRow(log_csv, 4);
  if (v.empty()) return {};
  return {v[2], v[3]};
}

struct Result {
  int robot_exit = 0, controller_exit = 0;
  json summary, robot, controller;
  json controller_summary;  ///< the run scored on the controller's estimate (null: none)
};

// A walk sent to the navigation goal (gx, gy) [m]: the robot's last log row has its root within
// 0.15 m of it (the walk's success radius plus its final stand's drift) and its goal columns at it
// (the controller's status carries a moved goal), and the robot's score measures the final error
// from it and counts the run a success.
inline void ExpectTheRobotEndedAtTheMovedGoal(const Result& r, const fs::path& log_csv, double gx,
                                              double gy) {
  const std::vector<double> xy = FinalRootXY(log_csv);
  ASSERT_EQ(xy.size(), 2u);
  EXPECT_NEAR(xy[0], gx, 0.15);
  EXPECT_NEAR(xy[1], gy, 0.15);
  const std::vector<double> goal = FinalGoalXY(log_csv);
  ASSERT_EQ(goal.size(), 2u);
  EXPECT_NEAR(goal[0], gx, 1e-6);
  EXPECT_NEAR(goal[1], gy, 1e-6);
  EXPECT_NEAR(r.summary["final_position_error_m"].get<double>(), std::hypot(xy[0] - gx, xy[1] - gy),
              0.01);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
}

class PairTest : public ::testing::Test {
 protected:
  // Moves this test process into a network namespace of its own (lo up, multicast routed on it)
  // and makes out_; skips the test where namespaces cannot be made.
  void EnterPrivateNetwork() {
    if (unshare(CLONE_NEWNET) != 0)
      GTEST_SKIP() << "cannot create a network namespace (needs root / CAP_SYS_ADMIN)";
    ASSERT_EQ(std::system("ip link set lo up && ip link set lo multicast on && "
                          "ip route add 224.0.0.0/4 dev lo"),
              0)
        << "iproute2's ip is needed (scripts/setup.sh installs it)";
    out_ = fs::path(::testing::TempDir()) /
           ("wbmppi_bridge_" +
            std::string(::testing::UnitTest::GetInstance()->current_test_info()->name()));
    fs::remove_all(out_);
    fs::create_directories(out_);
  }

  // Runs sim-robot in the foreground and control in the background (killed with SIGKILL after
  // kill_controller_s of wall time if > 0, else SIGTERM once the robot is done).
  Result RunPair(const std::string& config, const std::vector<std::string>& robot_sets,
                 const std::vector<std::string>& controller_sets, double kill_controller_s = 0,
                 const std::function<void()>& during = nullptr) {
    const std::string cli = WBMPPI_CLI;
    const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/" + config;
    std::vector<std::string> c = {cli, "control", cfg, "--quiet", "--out", out_ / "control"};
    for (const auto& s : controller_sets) c.insert(c.end(), {"--set", s});
    std::vector<std::string> r = {cli, "sim-robot", cfg, "--quiet", "--out", out_ / "robot"};
    for (const auto& s : robot_sets) r.insert(r.end(), {"--set", s});
    const pid_t controller = Spawn(c, out_ / "control.log");
    const pid_t robot = Spawn(r, out_ / "robot.log");
    Result res;
    if (kill_controller_s > 0) {
      std::this_thread::sleep_for(std::chrono::duration<double>(kill_controller_s));
      kill(controller, SIGKILL);
    }
    if (during) during();
    res.robot_exit = Wait(robot, 90);
    kill(controller, SIGTERM);
    res.controller_exit = Wait(controller, 10);
    res.summary = Read(out_ / "robot" / "summary.json");
    res.robot = Read(out_ / "robot" / "robot.json");
    res.controller = Read(out_ / "control" / "controller.json");
    res.controller_summary = Read(out_ / "control" / "summary.json");
    return res;
  }

  fs::path out_;
};

// The controller's mode changes as (from, to, reason, time).
inline std::vector<std::tuple<std::string, std::string, std::string, double>> Transitions(
    const json& c) {
  std::vector<std::tuple<std::string, std::string, std::string, double>> t;
  for (const json& x : c["transitions"])
    t.emplace_back(x["from"], x["to"], x["reason"], x["time_s"].get<double>());
  return t;
}

}  // namespace bridge_pair
