// The controller and the simulated robot as two ROS 1 nodes (bridge.transport: ros1), with a
// roscore that each test starts for itself inside its own network namespace: nothing reaches the
// host's interfaces. ROS's own command-line tools (rostopic, Python: a client independent of
// wbmppi's roscpp code) publish goals and read what the controller publishes. Skipped where
// network namespaces cannot be created or ROS 1 is not installed.
#include <gtest/gtest.h>

#include <chrono>
#include <cstdlib>
#include <fstream>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bridge_pair.h"

namespace {

using namespace bridge_pair;  // NOLINT: the shared helpers

constexpr char kMaster[] = "http://127.0.0.1:11311";

class Ros1BridgeTest : public PairTest {
 protected:
  void SetUp() override {
    if (!fs::exists("/usr/bin/roscore") || !fs::exists("/usr/bin/rostopic"))
      GTEST_SKIP() << "ROS 1 is not installed (scripts/setup.sh installs ros-core-dev)";
    EnterPrivateNetwork();
    if (IsSkipped() || HasFatalFailure()) return;
    // Every node of the test (and the tools) finds the master and is found on the loopback.
    setenv("ROS_MASTER_URI", kMaster, 1);
    setenv("ROS_IP", "127.0.0.1", 1);
    setenv("ROS_HOME", (out_ / "ros").c_str(), 1);
    // rostopic decodes unitree_legged_msgs with the genpy module the build made from ros/.
    setenv("PYTHONPATH", (fs::path(WBMPPI_CLI).parent_path() / "ros1py").c_str(), 1);
    setenv("ROS_PACKAGE_PATH", (std::string(WBMPPI_SOURCE_DIR) + "/ros:/usr/share").c_str(), 1);
    fs::create_directories(out_ / "ros");
    master_ = Spawn({"/usr/bin/roscore", "-p", "11311"}, out_ / "roscore.log");
    // Up once rostopic can ask it for its topics.
    for (int i = 0; i < 100 && !MasterUp(); ++i)
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    ASSERT_TRUE(MasterUp()) << "roscore did not start (" << (out_ / "roscore.log") << ")";
  }
  void TearDown() override {
    if (master_ > 0) {
      kill(master_, SIGINT);  // roscore shuts its master and rosout down on SIGINT
      if (Wait(master_, 15) == -1000) ADD_FAILURE() << "roscore did not stop on SIGINT";
    }
  }

  bool MasterUp() {
    return Wait(Spawn({"/usr/bin/rostopic", "list"}, out_ / "rostopic_list.log"), 10) == 0;
  }

  // `rostopic echo -n 1 topic` started now; its output file.
  pid_t Echo(const std::string& topic, const std::string& name) {
    return Spawn({"/usr/bin/rostopic", "echo", "-n", "1", topic}, out_ / (name + ".txt"));
  }
  std::string Text(const std::string& name) {
    std::ifstream f(out_ / (name + ".txt"));
    std::stringstream s;
    s << f.rdbuf();
    return s.str();
  }

  pid_t master_ = 0;
};

std::vector<std::string> Ros1(std::vector<std::string> sets) {
  sets.insert(sets.end(), {"bridge.transport=ros1"});
  return sets;
}

// In lock step, as over LCM and DDS: each result independent of the machine's load.
void ExpectCleanGoal(const Result& r) {
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 130);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_FALSE(r.summary["fell"]);
  EXPECT_EQ(r.robot["targets_rejected"], 0);
  EXPECT_EQ(r.controller["rejected"]["total"], 0);
  EXPECT_TRUE(r.robot["lock_step_given_up_s"].is_null());
  EXPECT_TRUE(r.robot["watchdog_trip_s"].is_null());
  // The estimate on /tf at 50 Hz and the plan at 10 Hz of robot time.
  const double t = r.summary["sim_time_s"];
  EXPECT_NEAR(r.controller["estimates_published"].get<double>(), 50 * t, 3);
  EXPECT_NEAR(r.controller["plans_published"].get<double>(), 10 * t, 2);
}

TEST_F(Ros1BridgeTest, TheGo1WalksToTheGoalAndRostopicReadsWhatItPublishes) {
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  pid_t plan = 0, samples = 0, tf = 0, status = 0, cmd = 0, state = 0;
  const Result r = RunPair("walk.yaml", lock, lock, 0, [&] {
    plan = Echo("/wbmppi/plan", "plan");
    samples = Echo("/wbmppi/samples", "samples");
    tf = Echo("/tf", "tf");
    status = Echo("/wbmppi/status", "status");
    cmd = Echo("/low_cmd", "low_cmd");
    state = Echo("/low_state", "low_state");
  });
  ExpectCleanGoal(r);
  for (pid_t p : {plan, samples, tf, status, cmd, state}) EXPECT_EQ(Wait(p, 20), 0);
  // The driver's frame, as a peer with the driver's definitions decodes it.
  EXPECT_NE(Text("low_cmd").find("head: [254, 239]"), std::string::npos) << Text("low_cmd");
  EXPECT_NE(Text("low_cmd").find("levelFlag: 255"), std::string::npos);
  EXPECT_NE(Text("low_cmd").find("mode: 10"), std::string::npos);  // servo
  EXPECT_NE(Text("low_state").find("quaternion: ["), std::string::npos) << Text("low_state");
  // Python's genpy decodes each message: the fields are where RViz looks for them.
  EXPECT_NE(Text("plan").find("frame_id: \"world\""), std::string::npos) << Text("plan");
  EXPECT_NE(Text("samples").find("ns: \"best\""), std::string::npos);
  EXPECT_NE(Text("samples").find("ns: \"samples\""), std::string::npos);
  EXPECT_NE(Text("tf").find("child_frame_id: \"base\""), std::string::npos) << Text("tf");
  EXPECT_NE(Text("status").find("wbmppi/controller"), std::string::npos) << Text("status");
}

TEST_F(Ros1BridgeTest, TheGo1PushesTheBoxForward) {
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  ExpectCleanGoal(RunPair("box_push_forward.yaml", lock, lock));
}

TEST_F(Ros1BridgeTest, TheGo1ClimbsTheBox) {
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  const Result r = RunPair("box_climb.yaml", lock, lock);
  ExpectCleanGoal(r);
  EXPECT_GT(r.summary["max_height_m"].get<double>(), 0.45);  // it stood on the 0.24 m box
}

TEST_F(Ros1BridgeTest, ARosControlRobotWalksToTheGoal) {
  // The Go1 behind ros_control's topics: positions only, the robot's own servo gains.
  const std::vector<std::string> sets =
      Ros1({"bridge.lock_step=true", "bridge.ros1.profile=ros_control"});
  ExpectCleanGoal(RunPair("walk.yaml", sets, sets));
}

// The log's rows without the phase and goal columns (1-4): the simulated robot learns the phase
// from the status topic, which over ROS 1 has its own connection and may come a step after the
// targets that followed it.
std::vector<std::string> PlantColumns(const fs::path& log_csv) {
  std::ifstream f(log_csv);
  std::vector<std::string> rows;
  for (std::string line; std::getline(f, line);) {
    std::stringstream in(line);
    std::string cell, row;
    for (int i = 0; std::getline(in, cell, ','); ++i)
      if (i == 0 || i > 4) row += cell + ",";
    rows.push_back(row);
  }
  return rows;
}

TEST_F(Ros1BridgeTest, LockStepRunsAreIdentical) {
  // Each topic has its own connection; the lock step holds a state that overtook its mocap pose,
  // so two runs give the same plant states, controls and times, row for row.
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  const Result a = RunPair("walk.yaml", lock, lock);
  ASSERT_EQ(a.robot_exit, 0);
  fs::rename(out_ / "robot", out_ / "first");
  const Result b = RunPair("walk.yaml", lock, lock);
  ASSERT_EQ(b.robot_exit, 0);
  const std::vector<std::string> first = PlantColumns(out_ / "first" / "log.csv"),
                                 second = PlantColumns(out_ / "robot" / "log.csv");
  ASSERT_GT(first.size(), 500u);
  ASSERT_EQ(first.size(), second.size());
  for (std::size_t i = 0; i < first.size(); ++i) ASSERT_EQ(first[i], second[i]) << "row " << i;
}

TEST_F(Ros1BridgeTest, AGoalFromRvizsNavGoalMovesTheWalk) {
  // RViz's "2D Nav Goal", as rostopic publishes it every 0.1 s from the start: each moves the
  // current phase's goal, so every phase ends up at (0.5, 0.5) instead of the config's (1, 0).
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  pid_t pub = 0;
  const Result r = RunPair("walk.yaml", lock, lock, 0, [&] {
    pub = Spawn({"/usr/bin/rostopic", "pub", "-r", "10", "/move_base_simple/goal",
                 "geometry_msgs/PoseStamped",
                 "{header: {frame_id: world}, pose: {position: {x: 0.5, y: 0.5, z: 0.0}, "
                 "orientation: {w: 1.0}}}"},
                out_ / "rostopic_pub.log");
  });
  kill(pub, SIGINT);
  Wait(pub, 10);
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_GT(r.controller["goals_received"].get<long>(), 10);
  EXPECT_FALSE(r.summary["fell"]);
  ExpectTheRobotEndedAtTheMovedGoal(r, out_ / "robot" / "log.csv", 0.5, 0.5);
}

TEST_F(Ros1BridgeTest, TwentyPercentOfStatesDroppedStillReachesTheGoal) {
  const Result r = RunPair(
      "walk.yaml", Ros1({"bridge.lock_step=true", "bridge.robot.state_drop_probability=0.2"}),
      Ros1({"bridge.lock_step=true"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_GT(r.robot["states_dropped"].get<long>(), 0);
}

TEST_F(Ros1BridgeTest, CorruptedStatesAreRejectedCountedAndNeverApplied) {
  // NaN fields in LowState (joints or IMU) and in the mocap pose: rejected, counted by channel.
  const Result r =
      RunPair("walk.yaml", Ros1({"bridge.lock_step=true", "bridge.robot.corrupt_every=10"}),
              Ros1({"bridge.lock_step=true"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const json& sent = r.robot["corrupted"];
  const json& rejected = r.controller["rejected"];
  for (const char* ch : {"leg_control_data", "state_estimator_data", "mocap"}) {
    EXPECT_GT(sent[ch].get<long>(), 10) << ch;
    EXPECT_EQ(rejected[ch], sent[ch]) << ch;
  }
}

TEST_F(Ros1BridgeTest, CorruptedTargetsAreRejectedByTheRobotAndNeverApplied) {
  // Every 25th LowCmd has a NaN target: the robot rejects those and nothing else. The first
  // commands may go out before the robot's subscription is connected (ROS 1 does not queue for
  // a subscriber that is not there yet): a few corrupted ones never reach it.
  const Result r = RunPair("walk.yaml", Ros1({"bridge.lock_step=true"}),
                           Ros1({"bridge.lock_step=true", "bridge.controller.corrupt_every=25"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const long corrupted = r.controller["targets_corrupted"], rejected = r.robot["targets_rejected"];
  EXPECT_GT(rejected, 100);
  EXPECT_LE(rejected, corrupted);
  EXPECT_GE(rejected, corrupted - 10);
  EXPECT_EQ(r.robot["rejected_by"]["low_cmd.motorCmd.q"], rejected) << r.robot.dump(2);
}

TEST_F(Ros1BridgeTest, AKilledControllerPutsTheRobotInDampingWithinTheWatchdogTime) {
  const Result r =
      RunPair("walk.yaml", Ros1({"run.duration_s=4", "run.stop_on_fall=false"}), Ros1({}), 2.5);
  ASSERT_EQ(r.robot_exit, 0);
  ASSERT_FALSE(r.robot["watchdog_trip_s"].is_null()) << r.robot.dump(2);
  const double feed = r.robot["trip_feed_wall_s"], trip_wall = r.robot["trip_wall_s"],
               before = r.robot["check_before_trip_wall_s"];
  EXPECT_GT(trip_wall - feed, 0.05);
  EXPECT_LE(before - feed, 0.05);
  EXPECT_EQ(r.robot["steps_kp_after_trip"], 0);
}

TEST_F(Ros1BridgeTest, ASecondControllerNodeOnLowCmdIsRejected) {
  // A second controller (another node name: one with the same name would make the master shut
  // the first down) joins a running walk: the robot keeps the first one's commands.
  const std::string cli = WBMPPI_CLI;
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  pid_t intruder = 0;
  const std::vector<std::string> lock = Ros1({"bridge.lock_step=true"});
  const Result r = RunPair("walk.yaml", lock, lock, 0, [&] {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    std::vector<std::string> args = {
        cli,     "control",         cfg,     "--quiet",
        "--out", out_ / "intruder", "--set", "bridge.ros1.controller_node=intruder"};
    for (const std::string& s : lock) args.insert(args.end(), {"--set", s});
    intruder = Spawn(args, out_ / "intruder.log");
  });
  kill(intruder, SIGTERM);
  Wait(intruder, 10);
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_GT(r.robot["rejected_by"]["low_cmd: a second publisher"].get<long>(), 100)
      << r.robot.dump(2);
  EXPECT_EQ(r.robot["targets_rejected"], r.robot["rejected_by"]["low_cmd: a second publisher"]);
}

TEST_F(Ros1BridgeTest, DampFromWbmppiSendAndStopFromRostopicEndTheController) {
  // Operator commands are std_msgs/String on /wbmppi/command: wbmppi send, or any ROS client. In
  // lock step: the robot's watchdog cannot trip on a busy machine before the damp arrives.
  const std::string cli = WBMPPI_CLI;
  const Result r = RunPair(
      "walk.yaml", Ros1({"bridge.lock_step=true", "run.duration_s=6", "run.stop_on_fall=false"}),
      Ros1({"bridge.lock_step=true"}), 0, [&] {
        std::this_thread::sleep_for(std::chrono::seconds(2));
        EXPECT_EQ(Wait(Spawn({cli, "send", "damp", "--transport", "ros1"}, out_ / "damp.log"), 20),
                  0);
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        EXPECT_EQ(Wait(Spawn({"/usr/bin/rostopic", "pub", "-1", "/wbmppi/command",
                              "std_msgs/String", "data: stop"},
                             out_ / "stop.log"),
                       20),
                  0);
      });
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 0);  // stopped by the command, not by the signal
  std::vector<std::string> reasons;
  for (const auto& [from, to, reason, time] : Transitions(r.controller)) reasons.push_back(reason);
  EXPECT_EQ(reasons, (std::vector<std::string>{"first state", "damp command", "stop command"}));
  ASSERT_FALSE(r.robot["first_damping_command_s"].is_null());
  EXPECT_EQ(r.robot["stiff_after_damping"], 0);
}

TEST_F(Ros1BridgeTest, NoMasterIsAClearErrorNotAHang) {
  const std::string cli = WBMPPI_CLI;
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  const int rc =
      Wait(Spawn({cli, "control", cfg, "--quiet", "--out", out_ / "control", "--set",
                  "bridge.transport=ros1", "--set", "bridge.ros1.master_uri=http://127.0.0.1:11399",
                  "--set", "bridge.ros1.master_timeout_s=1"},
                 out_ / "nomaster.log"),
           30);
  EXPECT_EQ(rc, 3);  // IoError
  std::ifstream f(out_ / "nomaster.log");
  std::stringstream s;
  s << f.rdbuf();
  EXPECT_NE(s.str().find("no master at http://127.0.0.1:11399"), std::string::npos) << s.str();
}

}  // namespace
