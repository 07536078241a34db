#include "wbmppi/bridge/sim_robot_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <nlohmann/json.hpp>
#include <thread>
#include <vector>

#include "wbmppi/bridge/transport.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/estimation/sensors.h"
#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/plant_loop.h"
#include "wbmppi/loop/wall_clock.h"
#include "wbmppi/planner/noise.h"
#include "wbmppi/plant/simulated_plant.h"
#include "wbmppi/safety/joint_limit_clamp.h"
#include "wbmppi/safety/torque_limit.h"
#include "wbmppi/safety/watchdog.h"
#include "wbmppi/task/goal_sequence.h"

namespace wbmppi {

namespace {

template <class T>
nlohmann::json Opt(const std::optional<T>& v) {
  return v ? nlohmann::json(*v) : nlohmann::json(nullptr);
}
}  // namespace

std::string ToJson(const RobotReport& r) {
  nlohmann::json j;
  j["targets_received"] = r.targets_received;
  j["targets_rejected"] = r.targets_rejected;
  j["rejected_by"] = r.rejected_by;
  j["steps"] = r.steps;
  j["damping_steps"] = r.damping_steps;
  j["steps_kp_after_trip"] = r.steps_kp_after_trip;
  j["watchdog_trip_s"] = Opt(r.watchdog_trip_s);
  j["last_target_s"] = Opt(r.last_target_s);
  j["trip_feed_wall_s"] = Opt(r.trip_feed_wall_s);
  j["trip_wall_s"] = Opt(r.trip_wall_s);
  j["check_before_trip_wall_s"] = Opt(r.check_before_trip_wall_s);
  j["first_damping_command_s"] = Opt(r.first_damping_command_s);
  j["stiff_after_damping"] = r.stiff_after_damping;
  j["states_sent"] = r.states_sent;
  j["states_dropped"] = r.states_dropped;
  j["corrupted"] = {{"leg_control_data", r.corrupted_leg},
                    {"state_estimator_data", r.corrupted_imu},
                    {"mocap", r.corrupted_mocap}};
  j["no_controller"] = r.no_controller;
  j["states_resent"] = r.states_resent;
  j["lock_step_given_up_s"] = Opt(r.lock_step_given_up_s);
  return j.dump(2) + "\n";
}

struct SimRobotNode::Impl final : RobotEvents {
  explicit Impl(const RunConfig& c)
      : config(c),
        rc(c.bridge.robot),
        plant(PlantSetupOf(c)),
        sensors(plant.model(), c.estimator.sensors, plant.robot()),
        transport(MakeRobotTransport(c.bridge, plant.model())),
        watchdog(c.bridge.robot.command_timeout_s),
        clamp(JointLimitClamp::FromModel(plant.model(), c.bridge.safety.joint_margin_rad)),
        torque(TorqueLimit::FromModel(plant.model(), c.bridge.safety.torque_fraction,
                                      c.bridge.safety.power_max_w)),
        faults(c.bridge.robot.seed, 0, 0),
        layout(plant.robot()) {
    // Until the first targets: hold the keyframe pose with the controller's gains.
    const mjData* d = plant.data();
    BridgeGains(c.bridge.controller, layout, &command.kp, &command.kd);
    for (int j = 0; j < layout.joints(); ++j) command.q_des[j] = d->qpos[layout.joint_qpos[j]];
  }

  double Wall() const { return watch.Elapsed(); }  // the watchdog's clock, never restarted

  void OnTargetsRejected(const char* field) override {
    ++report->targets_rejected;
    ++report->rejected_by[field];  // allocates once per kind of fault, never per valid message
  }

  void OnTargets(const PdCommand& targets, std::int64_t stamp_us) override {
    ++report->targets_received;
    reply_stamp_us = std::max(reply_stamp_us, stamp_us);
    if (tripped) return;  // latched: nothing applied after the watchdog tripped
    command = targets;
    have_command = true;
    watchdog.Feed(Wall());
    last_target_time = plant.time();
    if (command.IsDamping() && !report->first_damping_command_s)
      report->first_damping_command_s = plant.time();
    if (!command.IsDamping() && report->first_damping_command_s) ++report->stiff_after_damping;
  }

  void OnStatus(const ControllerStatus& status) override {
    phase = std::max(0, status.phase);
    completed = std::max(0, status.phases_completed);
    // A navigation goal moved the controller's goals: move this side's copy as GoalSequence::
    // Navigate does (every fixed-target phase from the current one on), for the log and scoring.
    if (status.has_goal && status.final_goal != final_goal) {
      final_goal = status.final_goal;
      for (size_t i = std::min<size_t>(phase, goals.size()); i < goals.size(); ++i)
        if (goals[i].target == GoalTarget::kFixed) {
          goals[i].position[0] = final_goal[0];
          goals[i].position[1] = final_goal[1];
        }
    }
  }

  void Drain() { transport->Poll(0, *this); }

  // Publishes this step's sensor messages, with the configured drops, pause and corruption.
  // force_mocap: also send the newest mocap sample when none is due (while paused).
  void PublishState(bool force_mocap = false) {
    const mjModel* m = plant.model();
    const mjData* d = plant.data();
    sensors.Sample(m, d, &sample);
    if (sample.mocap) {
      last_mocap = sample;
    } else if (force_mocap && last_mocap.mocap) {
      sample.mocap = true;
      sample.mocap_position = last_mocap.mocap_position;
      sample.mocap_quat = last_mocap.mocap_quat;
      sample.box_position = last_mocap.box_position;
    }
    // What this step sends, and what a resend sends again (never corrupted).
    clean_tau.fill(0);
    for (int j = 0; j < layout.joints(); ++j) clean_tau[j] = plant.JointTorque(j);
    std::copy(d->qpos + layout.root_qpos + 3, d->qpos + layout.root_qpos + 7, clean_quat.begin());
    if (!delayed.empty()) Delay();
    clean = sample;
    clean_id = report->steps;
    sent_stamp_us = ToMicros(sample.time);  // lock step: the reply must answer this state
    const double t = d->time;
    if (rc.state_pause_start_s >= 0 && t >= rc.state_pause_start_s &&
        t < rc.state_pause_start_s + rc.state_pause_s) {
      report->states_dropped += 1;
      return;
    }
    const bool corrupt = rc.corrupt_every > 0 && (report->steps + 1) % rc.corrupt_every == 0;
    int victim = corrupt ? static_cast<int>(corrupt_count++ % 3) : -1;
    if (victim == 2 && !sample.mocap) {  // mocap is sent at its own rate: corrupt the next one
      mocap_corruption_pending = true;
      victim = -1;
    }
    if (victim < 0 && mocap_corruption_pending && sample.mocap) {
      mocap_corruption_pending = false;
      victim = 2;
    }
    SensorSample sent = sample;
    std::array<double, 4> quat = clean_quat;
    if (victim == 0) {
      sent.q[report->steps % layout.joints()] = std::nan("");
      ++report->corrupted_leg;
    } else if (victim == 1) {
      quat[0] = 3.0;  // not a unit quaternion
      ++report->corrupted_imu;
    } else if (victim == 2) {
      sent.mocap_position[0] = std::nan("");
      ++report->corrupted_mocap;
    }
    auto dropped = [&] {
      if (rc.state_drop_probability > 0 && faults.Uniform() < rc.state_drop_probability) {
        ++report->states_dropped;
        return true;
      }
      return false;
    };
    if (sample.mocap && !dropped()) transport->SendMocap(sent, layout.object_qpos >= 0);
    if (!dropped()) transport->SendImu(sent, quat.data(), clean_id);
    if (!dropped()) transport->SendJoints(sent, clean_tau.data(), clean_id);
    ++report->states_sent;
  }

  // plant.perturb.state_delay_s: this step's measurement goes into the ring and the one measured
  // that long ago (the first one, until there is one that old) is sent instead, with its stamp.
  void Delay() {
    const std::size_t n = delayed.size();  // the delay in plant steps, plus one
    if (delayed_count == 0)
      for (DelayedState& e : delayed) e = {sample, clean_tau, clean_quat};
    delayed[delayed_count % n] = {sample, clean_tau, clean_quat};
    ++delayed_count;
    const DelayedState& old = delayed[delayed_count % n];  // pushed n - 1 steps ago
    sample = old.sample;
    clean_tau = old.tau;
    clean_quat = old.quat;
  }

  // Lock step: the last state's messages once more, each dropped with the configured probability
  // (its own stream, so the first sends' faults do not depend on how many resends there were).
  void Resend() {
    auto dropped = [&] {
      return rc.state_drop_probability > 0 && resend_faults.Uniform() < rc.state_drop_probability;
    };
    if (clean.mocap && !dropped()) transport->SendMocap(clean, layout.object_qpos >= 0);
    if (!dropped()) transport->SendImu(clean, clean_quat.data(), clean_id);
    if (!dropped()) transport->SendJoints(clean, clean_tau.data(), clean_id);
    ++report->states_resent;
  }

  // Lock step: handles messages until the targets answering the last state arrive (true), *stop
  // (true: the loop stops), or lock_step_timeout_s (false). Resends the state every
  // lock_step_resend_s meanwhile.
  bool WaitForReply(const std::atomic<bool>* stop) {
    const double start = Wall();
    double sent = start;
    while (reply_stamp_us < sent_stamp_us) {
      if (stop && stop->load()) return true;
      const double now = Wall();
      if (now - start > rc.lock_step_timeout_s) return false;
      if (now - sent >= rc.lock_step_resend_s) {
        Resend();
        sent = now;
      }
      transport->Poll(0.001, *this);
    }
    Drain();
    return true;
  }

  RunSummary Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop,
                 RobotReport* out) {
    report = out;
    const RunSettings& rs = config.run;
    const ScoringTargets scoring = TaskScoring(config);
    final_goal = scoring.final_goal;
    RunMonitor monitor(config.run, scoring, config.planner.seed, plant.state());
    RunSummary& s = monitor.summary();
    const mjData* d = plant.data();
    clock.Start();
    watch.Start();

    // Wait for the controller: publish the (paused) state every plant period until targets come.
    if (rc.wait_for_controller) {
      while (!have_command) {
        if (stop && stop->load()) {
          s.interrupted = true;
          return monitor.Finish();
        }
        if (Wall() > rc.wait_timeout_s) {
          report->no_controller = true;
          return monitor.Finish();
        }
        // Lock step: the same first state again (sampling anew would draw sensor noise as many
        // times as the controller took to start).
        if (config.bridge.lock_step && report->states_sent > 0)
          Resend();
        else
          PublishState(true);
        transport->Poll(0.002, *this);
      }
    }
    clock.Start();
    watch.Start();
    watchdog.Feed(0.0);
    bool lock = config.bridge.lock_step;
    long k0 = 0;  // the wall clock's step 0 (restarted when lock step gives up)
    PdCommand c;  // what the next step applies
    PlantLoopParts parts;
    parts.before_step = [&](long k) {
      if (lock && !WaitForReply(stop)) {
        lock = false;  // the controller stopped answering: the wall clock and the watchdog decide
        report->lock_step_given_up_s = d->time;
        k0 = k;
        clock.Start();
      }
      if (!lock) {
        clock.WaitForStep(k - k0);
        Drain();
      }
      const double wall = Wall();
      if (!tripped && !lock && watchdog.Expired(wall)) {
        tripped = true;
        report->watchdog_trip_s = d->time;
        report->last_target_s = last_target_time;
        report->trip_feed_wall_s = watchdog.last();
        report->trip_wall_s = wall;
        report->check_before_trip_wall_s = last_check_wall;
      }
      last_check_wall = wall;
      c = tripped ? DampingCommand(config.bridge.safety.damping_kd) : command;
      clamp.Apply(&c);
      double q[kMaxJoints], qd[kMaxJoints];
      for (int j = 0; j < layout.joints(); ++j) {
        q[j] = d->qpos[layout.joint_qpos[j]];
        qd[j] = d->qvel[layout.joint_dof[j]];
      }
      torque.Apply(&c, q, qd);
      return true;
    };
    // The phase and the final goal as the controller's status reports them.
    parts.status = [&] { return CommandStatus{phase, completed, 0.0, &final_goal}; };
    parts.tick = [](long) { return true; };  // the controller plans, in its own process
    parts.row = [&] {
      LogRow row;
      row.time = d->time;
      row.phase = phase;
      row.goal = goals[std::min<size_t>(phase, goals.size() - 1)].position.data();
      row.qpos = d->qpos;
      row.qvel = d->qvel;
      row.ctrl = c.q_des.data();
      return row;
    };
    parts.step = [&] {
      if (c.IsDamping()) ++report->damping_steps;
      if (tripped && *std::max_element(c.kp.begin(), c.kp.end()) > 0) ++report->steps_kp_after_trip;
      plant.StepPd(c);
      ++report->steps;
      PublishState();
    };
    PlantLoopSettings loop;
    loop.period_s = 1.0 / config.planner.rate_hz;
    loop.duration_s = rs.duration_s;
    loop.stop_on_fall = rs.stop_on_fall;
    RunPlantLoop(plant.state(), monitor, loop, parts, log, progress, stop);
    return monitor.Finish();
  }

  RunConfig config;
  const RobotNodeConfig& rc;
  SimulatedPlant plant;
  SimulatedSensors sensors;
  std::unique_ptr<RobotTransport> transport;
  Watchdog watchdog;
  JointLimitClamp clamp;
  TorqueLimit torque;
  NoiseStream faults;
  RobotDescription layout;
  WallClock clock{plant.timestep()};
  WallClock watch{plant.timestep()};  // Wall(): the watchdog's clock
  std::int64_t sent_stamp_us = 0;     // the last state sent (leg_control_data's stamp)
  std::int64_t reply_stamp_us = -1;   // the newest valid targets' stamp
  SensorSample clean;                 // the last state sent, as it was sampled
  std::array<double, kMaxJoints> clean_tau{};
  std::array<double, 4> clean_quat{1, 0, 0, 0};
  long clean_id = 0;
  NoiseStream resend_faults{config.bridge.robot.seed, 1, 0};
  SensorSample sample, last_mocap;
  PdCommand command;
  bool have_command = false, tripped = false;
  double last_target_time = 0;
  double last_check_wall = 0;  // the watchdog's previous check (Wall())
  int phase = 0, completed = 0;
  // The task's goals and the final goal it is scored at, as the controller's status reports them.
  std::vector<GoalPhase> goals = config.task.goals;
  std::array<double, 2> final_goal{};
  long corrupt_count = 0;
  struct DelayedState {
    SensorSample sample;
    std::array<double, kMaxJoints> tau;
    std::array<double, 4> quat;
  };
  // plant.perturb.state_delay_s: the last delay + 1 measurements (empty without a delay).
  std::vector<DelayedState> delayed =
      std::vector<DelayedState>(plant.state_delay_steps() > 0 ? plant.state_delay_steps() + 1 : 0);
  long delayed_count = 0;
  bool mocap_corruption_pending = false;
  RobotReport* report = nullptr;
};

SimRobotNode::SimRobotNode(const RunConfig& config) : impl_(std::make_unique<Impl>(config)) {}
SimRobotNode::~SimRobotNode() = default;

RunSummary SimRobotNode::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop,
                             RobotReport* report) {
  RobotReport local;
  return impl_->Run(log, progress, stop, report ? report : &local);
}

const mjModel* SimRobotNode::plant_model() const { return impl_->plant.model(); }

}  // namespace wbmppi
