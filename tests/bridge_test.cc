// The controller and simulated robot as two processes over LCM and over DDS, inside a private
// network namespace that each test creates for itself (multicast routed on its own loopback):
// nothing reaches the host's interfaces. Skipped where network namespaces cannot be created.
#include <dds/dds.h>
#include <fcntl.h>
#include <gtest/gtest.h>
#include <sched.h>
#include <signal.h>
#include <sys/wait.h>
#include <unistd.h>

#include <atomic>
#include <chrono>
#include <cmath>
#include <filesystem>
#include <fstream>
#include <functional>
#include <lcm/lcm-cpp.hpp>
#include <map>
#include <nlohmann/json.hpp>
#include <sstream>
#include <string>
#include <thread>
#include <vector>

#include "bridge_pair.h"
#include "pd_tau_targets_lcmt.hpp"
#include "ros2_msgs.h"

namespace {

using namespace bridge_pair;  // NOLINT: the shared helpers

class BridgeTest : public PairTest {
 protected:
  void SetUp() override { EnterPrivateNetwork(); }
};

TEST_F(BridgeTest, WalkReachesTheGoalAcrossTwoProcesses) {
  // Recorded with lcm-logger, as a lab would (README: recording and replay).
  const fs::path lcmlog = out_ / "walk.lcmlog";
  const pid_t logger =
      Spawn({"/usr/bin/lcm-logger", "-f", "--lcm-url=udpm://239.255.76.67:7667?ttl=0", lcmlog},
            out_ / "logger.log");
  // In lock step (the robot steps when the controller's answer has come), so the walk's goal does
  // not depend on how busy the machine is.
  const Result r = RunPair("walk.yaml", {"bridge.lock_step=true"}, {"bridge.lock_step=true"});
  kill(logger, SIGINT);
  Wait(logger, 10);
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 130);  // SIGTERM: a clean, reported stop
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_FALSE(r.summary["fell"]);
  EXPECT_EQ(r.robot["targets_rejected"], 0);
  EXPECT_TRUE(r.robot["watchdog_trip_s"].is_null());
  EXPECT_EQ(r.controller["rejected"]["total"], 0);
  EXPECT_EQ(r.controller["final_mode"], "stopped");
  EXPECT_GT(r.controller["iterations"].get<long>(), 100);

  // The controller scores and logs the run on its own estimate, as `run` scores the plant: the
  // same verdict, the time to goal within 5 control periods of the truth's and the final error
  // within 2 cm (the estimate, fed by mocap, stays within 5 mm of the truth here).
  const json& cs = r.controller_summary;
  ASSERT_TRUE(cs.is_object()) << "no control/summary.json";
  EXPECT_TRUE(cs["success"]) << cs.dump(2);
  EXPECT_FALSE(cs["fell"]);
  EXPECT_NEAR(cs["time_to_goal_s"].get<double>(), r.summary["time_to_goal_s"].get<double>(), 0.05);
  EXPECT_NEAR(cs["final_position_error_m"].get<double>(),
              r.summary["final_position_error_m"].get<double>(), 0.02);
  EXPECT_GT(cs["closed_loop_cost"].get<double>(), 0);  // lock step: the estimate's cost
  // One row per control period of the robot's time from its first state, none skipped; at each
  // time the robot logged, the targets the controller sent are those the robot applied and the
  // estimated root is within 2 cm of the true one.
  const Csv control = ReadCsv(out_ / "control" / "log.csv");
  const Csv robot = ReadCsv(out_ / "robot" / "log.csv");
  ASSERT_GE(control.rows.size(), 600u);
  ASSERT_EQ(control.columns, robot.columns);
  for (size_t i = 0; i < control.rows.size(); ++i)
    ASSERT_NEAR(control.rows[i][0], 0.01 * i, 1e-6) << "row " << i;
  const int x = control.Column("root_x"), u = control.Column("u_FR_hip");
  ASSERT_GE(x, 0);
  ASSERT_GE(u, 0);
  for (size_t i = 0; i < std::min(control.rows.size(), robot.rows.size()); ++i) {
    const std::vector<double>&c = control.rows[i], &t = robot.rows[i];
    ASSERT_EQ(c[0], t[0]) << "row " << i;
    EXPECT_LT(std::hypot(c[x] - t[x], c[x + 1] - t[x + 1]), 0.02) << "row " << i;
    for (int j = u; j < u + 12; ++j) ASSERT_NEAR(c[j], t[j], 1e-9) << "row " << i << " col " << j;
  }

  // The log holds every channel; targets decode and match what the controller published.
  lcm::LogFile log(lcmlog, "r");
  ASSERT_TRUE(log.good());
  std::map<std::string, long> events;
  long valid_targets = 0;
  while (const lcm::LogEvent* e = log.readNextEvent()) {
    ++events[e->channel];
    pd_tau_targets_lcmt m;
    if (e->channel == "pd_plustau_targets" && m.decode(e->data, 0, e->datalen) > 0) ++valid_targets;
  }
  const long published = r.controller["targets_published"];
  EXPECT_NEAR(events["pd_plustau_targets"], published, 0.02 * published);
  EXPECT_EQ(valid_targets, events["pd_plustau_targets"]);
  EXPECT_NEAR(events["leg_control_data"],
              r.robot["states_sent"].get<long>() + r.robot["states_resent"].get<long>(),
              0.02 * published);
  EXPECT_GT(events["state_estimator_data"], 0);
  EXPECT_GT(events["wbmppi_mocap"], 0);
  EXPECT_GT(events["wbmppi_status"], 0);
}

TEST_F(BridgeTest, DampCommandDampsAndStopEndsTheController) {
  const std::string cli = WBMPPI_CLI;
  const Result r = RunPair("walk.yaml", {"run.duration_s=4", "run.stop_on_fall=false"}, {}, 0, [&] {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    EXPECT_EQ(Wait(Spawn({cli, "send", "damp"}, out_ / "send_damp.log"), 10), 0);
    std::this_thread::sleep_for(std::chrono::milliseconds(500));
    EXPECT_EQ(Wait(Spawn({cli, "send", "stop"}, out_ / "send_stop.log"), 10), 0);
  });
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 0);  // stopped by the command, not by the signal
  EXPECT_EQ(r.controller["final_mode"], "stopped");
  std::vector<std::string> reasons;
  for (const auto& [from, to, reason, time] : Transitions(r.controller)) reasons.push_back(reason);
  EXPECT_EQ(reasons, (std::vector<std::string>{"first state", "damp command", "stop command"}));
  ASSERT_FALSE(r.robot["first_damping_command_s"].is_null());
  EXPECT_EQ(r.robot["stiff_after_damping"], 0);
  // After the stop the controller is gone: the robot's own watchdog keeps it in damping.
  EXPECT_FALSE(r.robot["watchdog_trip_s"].is_null());
  EXPECT_EQ(r.robot["steps_kp_after_trip"], 0);
}

TEST_F(BridgeTest, BoxPushSucceedsAcrossTwoProcesses) {
  // Lock step: the push's success does not depend on the machine's load (in real time on a busy
  // 2-core machine it did: 0.318 m against 0.3 once).
  const Result r =
      RunPair("box_push_forward.yaml", {"bridge.lock_step=true"}, {"bridge.lock_step=true"});
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_LE(r.summary["box_min_error_m"].get<double>(), 0.3);
  EXPECT_FALSE(r.summary["fell"]);
  EXPECT_TRUE(r.robot["lock_step_given_up_s"].is_null());
}

TEST_F(BridgeTest, LockStepRunsAreIdenticalWhateverTheResends) {
  // The same walk twice in lock step, the second resending every state after 2 ms without an
  // answer (so hundreds of duplicates reach the controller): the robot's logs are identical, value
  // for value (the wall-clock column aside).
  const std::vector<std::string> lock = {"bridge.lock_step=true", "run.duration_s=2"};
  const Result a = RunPair("walk.yaml", lock, lock);
  ASSERT_EQ(a.robot_exit, 0);
  const fs::path first = out_ / "first.csv";
  fs::copy_file(out_ / "robot" / "log.csv", first, fs::copy_options::overwrite_existing);
  fs::copy_file(out_ / "control" / "log.csv", out_ / "first_control.csv",
                fs::copy_options::overwrite_existing);
  std::vector<std::string> resending = lock;
  resending.push_back("bridge.robot.lock_step_resend_s=0.002");
  const Result b = RunPair("walk.yaml", resending, lock);
  ASSERT_EQ(b.robot_exit, 0);
  EXPECT_GT(b.robot["states_resent"].get<long>(), a.robot["states_resent"].get<long>());
  std::ifstream fa(first), fb(out_ / "robot" / "log.csv");
  std::string la, lb;
  long rows = 0;
  while (std::getline(fa, la)) {
    ASSERT_TRUE(std::getline(fb, lb)) << "second log ends at row " << rows;
    EXPECT_EQ(la, lb) << "row " << rows;
    if (la != lb) break;
    ++rows;
  }
  EXPECT_FALSE(std::getline(fb, lb)) << "second log is longer";
  EXPECT_EQ(rows, 201);  // header + 2 s at 100 Hz
  // And so are the controller's logs of its estimate (its planning times aside).
  Csv ca = ReadCsv(out_ / "first_control.csv"), cb = ReadCsv(out_ / "control" / "log.csv");
  const int planning = ca.Column("planning_ms");
  ASSERT_GE(planning, 0);
  ASSERT_EQ(ca.rows.size(), cb.rows.size());
  EXPECT_EQ(ca.rows.size(), 201u);  // 0 to 2 s, both ends
  for (size_t i = 0; i < ca.rows.size(); ++i) {
    ca.rows[i][planning] = cb.rows[i][planning] = 0;
    ASSERT_EQ(ca.rows[i], cb.rows[i]) << "row " << i;
  }
}

TEST_F(BridgeTest, KilledControllerPutsTheRobotInDampingWithinTheWatchdogTime) {
  const Result r = RunPair("walk.yaml", {"run.duration_s=4", "run.stop_on_fall=false"}, {}, 2.5);
  ASSERT_EQ(r.robot_exit, 0);
  ASSERT_FALSE(r.robot["watchdog_trip_s"].is_null()) << r.robot.dump(2);
  // Watchdog 0.05 s on the node's wall clock, checked every plant step: it trips at the first
  // check more than 0.05 s after the last feed, and not at the check before. Stated on the
  // watchdog's own clock, this holds however late the plant thread is scheduled.
  const double feed = r.robot["trip_feed_wall_s"], trip_wall = r.robot["trip_wall_s"],
               before = r.robot["check_before_trip_wall_s"];
  EXPECT_GT(trip_wall - feed, 0.05);
  EXPECT_LE(before - feed, 0.05);
  EXPECT_LT(before, trip_wall);
  const double trip = r.robot["watchdog_trip_s"];
  EXPECT_EQ(r.robot["steps_kp_after_trip"], 0);
  // Every plant step from the trip to the end was in damping.
  const long steps = r.robot["steps"], damping = r.robot["damping_steps"];
  EXPECT_GE(damping, steps - static_cast<long>(trip / 0.002) - 1);
}

TEST_F(BridgeTest, InLockStepAKilledControllerEndsTheWaitAndTheWatchdogDamps) {
  // The robot waits for answers in lock step; once the controller is gone it gives up after
  // lock_step_timeout_s (0.2 s of wall time here), goes on on the wall clock, and its command
  // watchdog puts it in damping at the first check: no stiff step after the trip.
  const std::vector<std::string> lock = {"bridge.lock_step=true",
                                         "bridge.robot.lock_step_timeout_s=0.2"};
  std::vector<std::string> robot = lock;
  robot.insert(robot.end(), {"run.duration_s=4", "run.stop_on_fall=false"});
  const Result r = RunPair("walk.yaml", robot, lock, 1.5);
  ASSERT_EQ(r.robot_exit, 0);
  ASSERT_FALSE(r.robot["lock_step_given_up_s"].is_null()) << r.robot.dump(2);
  ASSERT_FALSE(r.robot["watchdog_trip_s"].is_null()) << r.robot.dump(2);
  const double gave_up = r.robot["lock_step_given_up_s"], trip = r.robot["watchdog_trip_s"];
  EXPECT_EQ(trip, gave_up);  // the same step: the last feed is older than the wait
  EXPECT_EQ(r.robot["steps_kp_after_trip"], 0);
  const long steps = r.robot["steps"], damping = r.robot["damping_steps"];
  EXPECT_GE(damping, steps - static_cast<long>(std::lround(trip / 0.002)) - 1);
  // The run still ends: its last scored tick is one planner period before 4 s.
  EXPECT_NEAR(r.summary["sim_time_s"].get<double>(), 4.0, 0.011);
}

TEST_F(BridgeTest, StaleStateHoldsAndResumesCleanly) {
  const Result r = RunPair(
      "walk.yaml", {"bridge.robot.state_pause_start_s=1.5", "bridge.robot.state_pause_s=0.3"}, {});
  ASSERT_EQ(r.robot_exit, 0);
  // On the wall clock (the controller's hold is a timeout of wall time) both processes plan and
  // step in real time, so whether the walk then reaches its goal depends on the machine's load: a
  // fresh clone's test run beside two eval jobs ended 0.23 m short, standing. The goal over the
  // bridge is asserted in lock step (the drop, corruption and DDS tests); this test asserts the
  // hold and the resume, and their timing with a margin.
  EXPECT_TRUE(r.robot["watchdog_trip_s"].is_null());  // the controller kept sending (hold)
  const auto t = Transitions(r.controller);
  // The pause's hold is the first; once the robot has finished, its states stop and the
  // controller may hold again before it is stopped (later on a slow or loaded machine).
  double hold = -1, back = -1;
  for (const auto& [from, to, reason, time] : t) {
    EXPECT_NE(to, "damping") << reason;
    if (to == "hold" && hold < 0) hold = time;
    if (from == "hold" && to == "running" && back < 0) back = time;
  }
  ASSERT_GT(hold, 0);
  ASSERT_GT(back, hold);
  // Held for the pause less the state timeout (0.3 - 0.05 s), within scheduling jitter.
  EXPECT_NEAR(back - hold, 0.25, 0.05);
}

TEST_F(BridgeTest, TwentyPercentOfStateMessagesDroppedStillReachesTheGoal) {
  const Result r =
      RunPair("walk.yaml", {"bridge.lock_step=true", "bridge.robot.state_drop_probability=0.2"},
              {"bridge.lock_step=true"});
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const double sent = r.robot["states_sent"], dropped = r.robot["states_dropped"];
  // Three messages per step (mocap every 5th step): 2.2 per step, 20 % of them dropped.
  EXPECT_NEAR(dropped / (2.2 * sent), 0.2, 0.02);
}

// plant.perturb.state_delay_s on the simulated robot: each of its state messages carries what was
// measured that long before (with that time's stamp). In lock step the controller then plans on
// a state 20 ms old: the robot's path leaves the undelayed run's, and the walk still gets there.
TEST_F(BridgeTest, AStateDelayOnTheRobotDelaysWhatTheControllerSees) {
  const std::vector<std::string> lock = {"bridge.lock_step=true"};
  auto log = [&] {
    std::ifstream f(out_ / "robot" / "log.csv");
    return std::string(std::istreambuf_iterator<char>(f), {});
  };
  const Result plain = RunPair("walk.yaml", lock, lock);
  ASSERT_EQ(plain.robot_exit, 0);
  const std::string plain_log = log();
  std::vector<std::string> delayed = lock;
  delayed.push_back("plant.perturb.state_delay_s=0.02");
  const Result late = RunPair("walk.yaml", delayed, lock);
  ASSERT_EQ(late.robot_exit, 0);
  EXPECT_TRUE(late.summary["success"]) << late.summary.dump(2);
  EXPECT_NE(log(), plain_log);
  // The same state again gives the same run: the delay is a fixed number of plant steps.
  const std::string late_log = log();
  ASSERT_EQ(RunPair("walk.yaml", delayed, lock).robot_exit, 0);
  EXPECT_EQ(log(), late_log);
}

TEST_F(BridgeTest, CorruptedMessagesAreRejectedCountedAndNeverApplied) {
  const Result r = RunPair("walk.yaml", {"bridge.lock_step=true", "bridge.robot.corrupt_every=10"},
                           {"bridge.lock_step=true", "bridge.controller.corrupt_every=50"});
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const json& sent = r.robot["corrupted"];
  const json& rejected = r.controller["rejected"];
  for (const char* ch : {"leg_control_data", "state_estimator_data", "mocap"}) {
    EXPECT_GT(sent[ch].get<long>(), 50) << ch;
    EXPECT_EQ(rejected[ch], sent[ch]) << ch;
  }
  // Targets corrupted by the controller: all rejected by the robot (a last one or two may have
  // been sent after the robot finished).
  const long corrupted = r.controller["targets_corrupted"],
             robot_rejected = r.robot["targets_rejected"];
  EXPECT_GT(robot_rejected, 50);
  EXPECT_LE(robot_rejected, corrupted);
  EXPECT_GE(robot_rejected, corrupted - 2);
}

TEST_F(BridgeTest, TiltBeyondTheThresholdDamps) {
  const Result r = RunPair("walk.yaml",
                           {"run.duration_s=4", "run.stop_on_fall=false", "run.push.enabled=true",
                            "run.push.force=[0,200,0]", "run.push.duration_s=0.2"},
                           {});
  ASSERT_EQ(r.robot_exit, 0);
  bool tilt = false;
  for (const auto& [from, to, reason, time] : Transitions(r.controller))
    tilt |= to == "damping" && reason == "tilt";
  EXPECT_TRUE(tilt) << r.controller.dump(2);
  ASSERT_FALSE(r.robot["first_damping_command_s"].is_null());
  const double damp = r.robot["first_damping_command_s"];
  EXPECT_GE(damp, 2.0);  // the push starts at 2 s
  EXPECT_LE(damp, 2.6);
  EXPECT_EQ(r.robot["stiff_after_damping"], 0);  // latched: damping only from then on
}

// Over DDS: Unitree's unitree_go profile unless a test says otherwise, on the namespace's
// loopback.
// ---

std::vector<std::string> Dds(std::vector<std::string> sets) {
  sets.insert(sets.end(), {"bridge.transport=dds", "bridge.dds.interface=lo"});
  return sets;
}

// In lock step, as over LCM: each result independent of the machine's load.
void ExpectCleanGoalOverDds(const Result& r) {
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 130);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_FALSE(r.summary["fell"]);
  EXPECT_EQ(r.robot["targets_rejected"], 0);
  EXPECT_EQ(r.controller["rejected"]["total"], 0);
  EXPECT_TRUE(r.robot["lock_step_given_up_s"].is_null());
  EXPECT_TRUE(r.robot["watchdog_trip_s"].is_null());
  // The estimate on /tf at 50 Hz and the plan on /wbmppi/plan at 10 Hz of robot time.
  EXPECT_NEAR(r.controller["estimates_published"].get<double>(),
              50 * r.summary["sim_time_s"].get<double>(), 3);
  EXPECT_NEAR(r.controller["plans_published"].get<double>(),
              10 * r.summary["sim_time_s"].get<double>(), 2);
}

TEST_F(BridgeTest, OverDdsTheGo2WalksToTheGoal) {
  ExpectCleanGoalOverDds(
      RunPair("go2_walk.yaml", Dds({"bridge.lock_step=true"}), Dds({"bridge.lock_step=true"})));
}

TEST_F(BridgeTest, OverDdsTheGo2PushesTheBoxToItsTarget) {
  ExpectCleanGoalOverDds(RunPair("go2_box_push_forward.yaml", Dds({"bridge.lock_step=true"}),
                                 Dds({"bridge.lock_step=true"})));
}

TEST_F(BridgeTest, OverDdsTheGo2ClimbsTheBox) {
  // The Go2's own climb on its own topics, with the controller's EKF in the loop (the config trusts
  // leg kinematics less while the feet strike the box's edge: docs/ROBOTS.md).
  const Result r =
      RunPair("go2_box_climb.yaml", Dds({"bridge.lock_step=true"}), Dds({"bridge.lock_step=true"}));
  ExpectCleanGoalOverDds(r);
  EXPECT_GT(r.summary["max_height_m"].get<double>(), 0.45);  // it stood on the 0.24 m box
}

TEST_F(BridgeTest, OverDdsTheControllerIdentifiesTheRobotsPayloadAndPlansOnIt) {
  // The simulated Go1 carries 1.5 kg the controller's model lacks; the controller identifies it
  // from its EKF's estimate and the targets it sent (lock step), plans on it, and walks. Reading an
  // estimate, the fit marginalises its start-state errors (docs/IDENTIFICATION.md): 1.50 kg here
  // with seed 42 (1.06 kg before it did). In process over ten seeds the end estimate is within
  // 0.24 kg, so the bound is twice that: the payload is seen, planned with, and about right.
  const Result r =
      RunPair("walk.yaml", Dds({"bridge.lock_step=true", "plant.perturb.payload_kg=1.5"}),
              Dds({"bridge.lock_step=true", "identify.enabled=true"}));
  ExpectCleanGoalOverDds(r);
  const json& payload = r.controller["identification"]["payload_kg"];
  RecordProperty("payload_estimate_kg", std::to_string(payload["estimate"].get<double>()));
  EXPECT_TRUE(payload["identified"]) << r.controller.dump(2);
  EXPECT_NEAR(payload["estimate"].get<double>(), 1.5, 0.5);
}

TEST_F(BridgeTest, OverDdsARos2ControlRobotWalksToTheGoal) {
  // The Go1 behind ros2_control's topics (JointState + Imu in, a forward position controller's
  // Float64MultiArray out): positions only, the robot's own servo gains, no foot contact.
  const std::vector<std::string> sets =
      Dds({"bridge.lock_step=true", "bridge.dds.profile=ros2_control"});
  const Result r = RunPair("walk.yaml", sets, sets);
  ExpectCleanGoalOverDds(r);
}

TEST_F(BridgeTest, OverDdsTheHumanoidStandsThroughItsShoveOnUnitreeHg) {
  // MuJoCo's humanoid behind robot.motor_pd (21 geared torque motors as PD servos) on the G1's
  // topics: the robot applies the model's own servos, and the safety layer's torque limit is each
  // motor's (gear x control range), so the 100 N shove at 1 s is taken as in one process. Both
  // sides run the servos at kp twice each motor's gear (kd kp/50), half the config's, and plan 30
  // samples at sigma 0.1 0.5 s ahead, the config's former planner: with those no command asks a
  // motor for more than it has in this lock-step run, so a limited command would be a safety limit
  // tighter than the motor's. With the config's gains they ask for more 495 times, and with these
  // gains but 18 samples 0.8 s ahead 477 times; the layer cuts them to the motor's own limit, as
  // the motor itself would
  const std::vector<std::string> sets =
      Dds({"bridge.lock_step=true", "bridge.dds.profile=unitree_hg", "robot.motor_pd.kp_per_gear=2",
           "planner.samples=30", "planner.horizon=50", "planner.sigma=[0.1]"});
  const Result r = RunPair("humanoid_stand_pd.yaml", sets, sets);
  ExpectCleanGoalOverDds(r);
  EXPECT_EQ(r.controller["torques_limited"], 0);
}

TEST_F(BridgeTest, OverDdsAGoalOnGoalPoseMovesTheWalk) {
  // RViz2's "2D Goal Pose": a PoseStamped on rt/goal_pose, published here every 0.1 s from the
  // start by a plain DDS writer. Each moves the current phase's goal, so every phase ends up at
  // (0.5, 0.5) instead of the config's (1, 0). A plain reader of rt/wbmppi/plan sees the plan's
  // root path head there.
  std::atomic<bool> done{false};
  long paths = 0;
  double last_x = 0, last_y = 0, start_z = 0;
  std::thread publisher([&] {
    const dds_entity_t domain = dds_create_domain(
        0,
        "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"lo\"/>"
        "</Interfaces></General></Domain></CycloneDDS>");
    const dds_entity_t participant = dds_create_participant(0, nullptr, nullptr);
    const dds_entity_t topic = dds_create_topic(
        participant, &geometry_msgs_msg_dds__PoseStamped__desc, "rt/goal_pose", nullptr, nullptr);
    const dds_entity_t writer = dds_create_writer(participant, topic, nullptr, nullptr);
    const dds_entity_t plan_topic = dds_create_topic(participant, &nav_msgs_msg_dds__Path__desc,
                                                     "rt/wbmppi/plan", nullptr, nullptr);
    const dds_entity_t reader = dds_create_reader(participant, plan_topic, nullptr, nullptr);
    char frame[] = "world";
    geometry_msgs_msg_dds__PoseStamped_ goal{};
    goal.header.frame_id = frame;
    goal.pose.position = {0.5, 0.5, 0.0};
    goal.pose.orientation = {0, 0, 0, 1};
    while (!done) {
      void* sample[1] = {nullptr};
      dds_sample_info_t info;
      while (dds_take(reader, sample, &info, 1, 1) > 0) {
        const auto* path = static_cast<const nav_msgs_msg_dds__Path_*>(sample[0]);
        if (info.valid_data && path->poses._length > 1 &&
            std::string(path->header.frame_id) == "world") {
          ++paths;
          const auto& last = path->poses._buffer[path->poses._length - 1].pose.position;
          last_x = last.x;
          last_y = last.y;
          start_z = path->poses._buffer[0].pose.position.z;
        }
        dds_return_loan(reader, sample, 1);
      }
      dds_write(writer, &goal);
      std::this_thread::sleep_for(std::chrono::milliseconds(100));
    }
    dds_delete(participant);
    dds_delete(domain);
  });
  const Result r =
      RunPair("go2_walk.yaml", Dds({"bridge.lock_step=true"}), Dds({"bridge.lock_step=true"}));
  done = true;
  publisher.join();
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_GT(r.controller["goals_received"].get<long>(), 10);
  EXPECT_FALSE(r.summary["fell"]);
  EXPECT_GT(paths, 20);           // 10 Hz of robot time, polled every 0.1 s of wall time
  EXPECT_NEAR(last_x, 0.5, 0.2);  // the last plan ends near the goal, at standing height
  EXPECT_NEAR(last_y, 0.5, 0.2);
  EXPECT_NEAR(start_z, 0.3, 0.1);
  ExpectTheRobotEndedAtTheMovedGoal(r, out_ / "robot" / "log.csv", 0.5, 0.5);
}

TEST_F(BridgeTest, OverDdsDampCommandDampsAndStopEndsTheController) {
  // wbmppi send over DDS (std_msgs/String on rt/wbmppi/command), as over LCM.
  const std::string cli = WBMPPI_CLI;
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/go2_walk.yaml";
  auto send = [&](const char* what) {
    return Wait(Spawn({cli, "send", what, "--config", cfg, "--set", "bridge.dds.interface=lo"},
                      out_ / (std::string("send_") + what + ".log")),
                20);
  };
  // In lock step: the robot's watchdog cannot trip on a busy machine before the damp arrives.
  const Result r = RunPair(
      "go2_walk.yaml", Dds({"bridge.lock_step=true", "run.duration_s=6", "run.stop_on_fall=false"}),
      Dds({"bridge.lock_step=true"}), 0, [&] {
        std::this_thread::sleep_for(std::chrono::seconds(2));
        EXPECT_EQ(send("damp"), 0);
        std::this_thread::sleep_for(std::chrono::milliseconds(500));
        EXPECT_EQ(send("stop"), 0);
      });
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_EQ(r.controller_exit, 0);  // stopped by the command, not by the signal
  std::vector<std::string> reasons;
  for (const auto& [from, to, reason, time] : Transitions(r.controller)) reasons.push_back(reason);
  EXPECT_EQ(reasons, (std::vector<std::string>{"first state", "damp command", "stop command"}));
  ASSERT_FALSE(r.robot["first_damping_command_s"].is_null());
  EXPECT_EQ(r.robot["stiff_after_damping"], 0);
}

TEST_F(BridgeTest, OverDdsAWrongCrcIsRejectedByTheRobotAndNeverApplied) {
  // Every 25th LowCmd_ goes out with a wrong crc: the robot rejects those and nothing else, and
  // the walk still reaches its goal. The first few commands may be lost before discovery has
  // matched the robot's reader (volatile QoS, as ROS 2's default) and the last after it finished:
  // a handful of the corrupted ones never reach it.
  const Result r = RunPair("go2_walk.yaml", Dds({"bridge.lock_step=true"}),
                           Dds({"bridge.lock_step=true", "bridge.dds.corrupt_crc_every=25"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const long sent = r.controller["targets_published"], rejected = r.robot["targets_rejected"];
  EXPECT_GT(rejected, 100);
  EXPECT_LE(rejected, sent / 25);
  EXPECT_GE(rejected, sent / 25 - 10);
  EXPECT_EQ(r.robot["rejected_by"]["lowcmd.crc"], rejected) << r.robot["rejected_by"].dump();
}

TEST_F(BridgeTest, OverDdsTwentyPercentOfStatesDroppedStillReachesTheGoal) {
  const Result r = RunPair(
      "go2_walk.yaml", Dds({"bridge.lock_step=true", "bridge.robot.state_drop_probability=0.2"}),
      Dds({"bridge.lock_step=true"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_GT(r.robot["states_dropped"].get<long>(), 0);
}

TEST_F(BridgeTest, OverDdsCorruptedStatesAreRejectedCountedAndNeverApplied) {
  // NaN fields in LowState_ (joints or IMU) and in the mocap pose: rejected, counted by channel.
  const Result r =
      RunPair("go2_walk.yaml", Dds({"bridge.lock_step=true", "bridge.robot.corrupt_every=10"}),
              Dds({"bridge.lock_step=true"}));
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  const json& sent = r.robot["corrupted"];
  const json& rejected = r.controller["rejected"];
  for (const char* ch : {"leg_control_data", "state_estimator_data", "mocap"}) {
    EXPECT_GT(sent[ch].get<long>(), 10) << ch;
    EXPECT_EQ(rejected[ch], sent[ch]) << ch;
  }
}

TEST_F(BridgeTest, OverDdsAKilledControllerPutsTheRobotInDampingWithinTheWatchdogTime) {
  const Result r =
      RunPair("go2_walk.yaml", Dds({"run.duration_s=4", "run.stop_on_fall=false"}), Dds({}), 2.5);
  ASSERT_EQ(r.robot_exit, 0);
  ASSERT_FALSE(r.robot["watchdog_trip_s"].is_null()) << r.robot.dump(2);
  const double feed = r.robot["trip_feed_wall_s"], trip_wall = r.robot["trip_wall_s"],
               before = r.robot["check_before_trip_wall_s"];
  EXPECT_GT(trip_wall - feed, 0.05);
  EXPECT_LE(before - feed, 0.05);
  EXPECT_EQ(r.robot["steps_kp_after_trip"], 0);
}

TEST_F(BridgeTest, OverDdsASecondPublisherOnLowcmdIsRejected) {
  // A second controller joins a running walk: the robot keeps the first one's commands and rejects
  // every one of the second's while the first is alive.
  const std::string cli = WBMPPI_CLI;
  const std::string cfg = std::string(WBMPPI_SOURCE_DIR) + "/configs/go2_walk.yaml";
  pid_t intruder = 0;
  const std::vector<std::string> lock = Dds({"bridge.lock_step=true"});
  const Result r = RunPair("go2_walk.yaml", lock, lock, 0, [&] {
    std::this_thread::sleep_for(std::chrono::seconds(2));
    std::vector<std::string> args = {cli, "control", cfg, "--quiet", "--out", out_ / "intruder"};
    for (const std::string& s : lock) args.insert(args.end(), {"--set", s});
    intruder = Spawn(args, out_ / "intruder.log");
  });
  kill(intruder, SIGTERM);
  Wait(intruder, 10);
  ASSERT_EQ(r.robot_exit, 0);
  EXPECT_TRUE(r.summary["success"]) << r.summary.dump(2);
  EXPECT_GT(r.robot["rejected_by"]["lowcmd: a second publisher"].get<long>(), 100)
      << r.robot.dump(2);
  EXPECT_EQ(r.robot["targets_rejected"], r.robot["rejected_by"]["lowcmd: a second publisher"]);
}

}  // namespace
