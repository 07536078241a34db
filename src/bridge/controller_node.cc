#include "wbmppi/bridge/controller_node.h"

#include <algorithm>
#include <chrono>
#include <cmath>
#include <fstream>
#include <nlohmann/json.hpp>
#include <thread>

#include "wbmppi/bridge/transport.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"
#include "wbmppi/estimation/state_estimator.h"
#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/identify/model_identifier.h"
#include "wbmppi/loop/closed_loop_cost.h"
#include "wbmppi/loop/control_step.h"
#include "wbmppi/loop/epoch_planner.h"
#include "wbmppi/loop/identified_planner_model.h"
#include "wbmppi/loop/planner_thread.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/plant_loop.h"
#include "wbmppi/loop/triple_buffer.h"
#include "wbmppi/plant/simulated_plant.h"
#include "wbmppi/plant/state_map.h"
#include "wbmppi/safety/joint_limit_clamp.h"
#include "wbmppi/safety/tilt_check.h"
#include "wbmppi/safety/torque_limit.h"
#include "wbmppi/safety/watchdog.h"
#include "wbmppi/task/goal_sequence.h"

namespace wbmppi {

namespace {

using Clock = std::chrono::steady_clock;

}  // namespace

std::string ToJson(const ControllerReport& r) {
  nlohmann::json j;
  j["final_mode"] = ModeName(r.final_mode);
  nlohmann::json tr = nlohmann::json::array();
  for (const SafetyTransition& t : r.transitions)
    tr.push_back({{"time_s", t.time},
                  {"from", ModeName(t.from)},
                  {"to", ModeName(t.to)},
                  {"reason", t.reason}});
  j["transitions"] = tr;
  j["states_received"] = r.states_received;
  j["imu_received"] = r.imu_received;
  j["mocap_received"] = r.mocap_received;
  j["rejected"] = {{"leg_control_data", r.rejected_leg},
                   {"state_estimator_data", r.rejected_imu},
                   {"mocap", r.rejected_mocap},
                   {"command", r.rejected_command},
                   {"total", r.rejected()}};
  j["targets_published"] = r.targets_published;
  j["estimates_published"] = r.estimates_published;
  j["plans_published"] = r.plans_published;
  j["goals_received"] = r.goals_received;
  j["targets_corrupted"] = r.targets_corrupted;
  j["joints_clamped"] = r.joints_clamped;
  j["torques_limited"] = r.torques_limited;
  if (!r.identified.empty()) {
    nlohmann::json id = nlohmann::json::object();
    for (const IdentifiedValue& v : r.identified)
      id[v.name] = {{"identified", v.identified},
                    {"estimate", v.estimate},
                    {"std", v.std},
                    {"prior_std", v.prior_std}};
    j["identification"] = id;
  }
  j["iterations"] = r.iterations;
  j["overruns"] = r.overruns;
  j["planning_rate_hz"] = r.planning_rate_hz;
  j["wall_s"] = r.wall_s;
  j["interrupted"] = r.interrupted;
  j["last_error"] = r.last_error;
  return j.dump(2) + "\n";
}

struct ControllerNode::Impl final : ControllerEvents {
  explicit Impl(const RunConfig& c)
      : config(c),
        bc(c.bridge),
        stack(BuildPlanningStack(c)),
        transport(MakeControllerTransport(c.bridge, stack.model.get())),
        estimator(stack.model.get(), c.estimator,
                  RobotDescription::FromModel(stack.model.get(), c.robot, "estimator",
                                              c.task.object_body())),
        supervisor(c.bridge.safety),
        // Lock step: the robot does not step while it waits for an answer (resending its state),
        // so a state is stale only when the robot has given up waiting.
        state_watchdog(c.bridge.lock_step ? c.bridge.robot.lock_step_timeout_s
                                          : c.bridge.safety.state_timeout_s),
        clamp(JointLimitClamp::FromModel(stack.model.get(), c.bridge.safety.joint_margin_rad)),
        torque(TorqueLimit::FromModel(stack.model.get(), c.bridge.safety.torque_fraction,
                                      c.bridge.safety.power_max_w)),
        layout(RobotDescription::FromModel(stack.model.get(), c.robot, "controller",
                                           c.task.object_body())) {
    layout.RequireFloating("bridge", "the robot state on the wire (a root pose and an IMU)");
    const mjModel* m = stack.model.get();
    mj_fwdPosition(m, view_data.get());
    monitor.emplace(config.run, TaskScoring(config), config.planner.seed, view);  // validates
    qpos.assign(m->qpos0, m->qpos0 + m->nq);
    qvel.assign(m->nv, 0.0);
    q_init.assign(m->nu, 0.0);
    BridgeGains(bc.controller, layout, &kp, &kd);
    if (c.identify.enabled) {  // the identifier predicts with the robot's model file, unperturbed
      identify_model = LoadPlantModel(PlantSetupOf(c));
      RequireIdentifiableEstimate(StateMap(identify_model.get(), m).identity());
      identify_qpos.resize(m->nq);
      identify_qvel.resize(m->nv);
      if (c.identify.plan_on_estimate)
        planner_model =
            std::make_unique<IdentifiedPlannerModel>(*stack.planner, c.robot, c.identify);
    }
    // Plans for a transport that publishes them: the rollouts record their root paths.
    if (transport->WantsPlans() && bc.controller.plan_rate_hz > 0)
      stack.planner->RecordRootPaths(bc.controller.plan_stride);
  }

  double Now() const { return std::chrono::duration<double>(Clock::now() - wall0).count(); }

  // Full pose from the newest mocap and encoders; resets the estimator.
  void ResetEstimator() {
    for (int i = 0; i < 3; ++i) qpos[layout.root_qpos + i] = mocap.mocap_position[i];
    for (int i = 0; i < 4; ++i) qpos[layout.root_qpos + 3 + i] = mocap.mocap_quat[i];
    for (int j = 0; j < layout.joints(); ++j) qpos[layout.joint_qpos[j]] = sample.q[j];
    if (layout.object_qpos >= 0)
      for (int i = 0; i < layout.object_coords; ++i)
        qpos[layout.object_qpos + i] = mocap.box_position[i];
    estimator.Reset(qpos.data());
    have_estimate = true;
  }

  void OnRejected(StateChannel channel, const char* field) override {
    switch (channel) {
      case StateChannel::kJoints:
        ++report.rejected_leg;
        break;
      case StateChannel::kImu:
        ++report.rejected_imu;
        break;
      case StateChannel::kMocap:
        ++report.rejected_mocap;
        break;
      case StateChannel::kOperator:
        ++report.rejected_command;
        break;
    }
    report.last_error = field;
  }

  void OnJoints(const SensorSample& part, std::int64_t stamp_us) override {
    const double t_prev = sample.time;
    if (bc.lock_step && have_estimate && stamp_us <= last_leg_us) {
      ControlStep(Now());  // a resent state: answer it again, estimate unchanged
      return;
    }
    last_leg_us = stamp_us;
    sample.time = part.time;
    sample.q = part.q;
    sample.qd = part.qd;
    ++report.states_received;
    if (!have_imu || !have_mocap) return;  // the first estimate needs every sensor once
    if (!have_estimate) {
      ResetEstimator();
    } else {
      const double dt = std::clamp(sample.time - t_prev, 1e-4, 0.02);
      estimator.Update(sample, dt);
    }
    UpdateView();
    if (!core) StartCore();  // from the first estimate on
    sample.mocap = false;
    Identify();
    state_watchdog.Feed(Now());
    last_state_wall = Now();
    robot_clock_offset.store(sample.time - last_state_wall, std::memory_order_relaxed);
    PublishEstimate();
    SendEstimate();
    if (bc.lock_step) {  // answer every state at once; the time spent planning is not staleness
      ControlStep(Now());
      state_watchdog.Feed(Now());
      last_state_wall = Now();
    }
    core->Pass();  // after the answer: the row holds the targets that answered this state
  }

  // The estimate as the loop core's state: its time, the targets in force, positions and contacts.
  void UpdateView() {
    const mjModel* m = stack.model.get();
    mjData* v = view_data.get();
    estimator.State(v->qpos, v->qvel);
    v->time = sample.time;
    for (int j = 0; j < layout.joints(); ++j) v->ctrl[j] = last_command.q_des[j];
    mj_fwdPosition(m, v);
  }

  // identify.enabled: while running, the targets sent at the last state (the position servos'
  // ctrl) and the estimate this state gave; the identifier starts at each running epoch.
  void Identify() {
    if (!identify_model || supervisor.mode() != SafetyMode::kRunning) return;
    estimator.State(identify_qpos.data(), identify_qvel.data());
    if (identify_epoch != epoch) {  // a new running epoch: its targets started at q_init
      identifier = std::make_unique<ModelIdentifier>(identify_model.get(), layout.root_body,
                                                     config.identify, q_init.data(),
                                                     /*reads_estimate=*/true);
      identifier->Reset(identify_qpos.data(), identify_qvel.data(), sample.time);
      identify_epoch = epoch;
      return;
    }
    if (!identifier->Step(last_command.q_des.data(), identify_qpos.data(), identify_qvel.data(),
                          sample.time) ||
        !planner_model)
      return;
    if (bc.lock_step) return planner_model->Apply(identifier->planned());  // between iterations
    planned_mailbox.back() = identifier->planned();  // the planner thread applies it
    planned_mailbox.Publish();
  }

  // Lock step: one planner iteration from `x` when 1/rate_hz of robot time has passed since the
  // last (at once in a new running epoch, from its q_init), as PlannerThread would plan it.
  void PlanInline(const StateSample& x) {
    if (x.epoch == 0) return;
    if (x.epoch != inline_planner->epoch()) next_plan_s = x.time;  // a new epoch plans at once
    if (x.time < next_plan_s - 1e-9) return;
    while (next_plan_s <= x.time + 1e-9) next_plan_s += 1.0 / config.planner.rate_hz;
    inline_planner->Plan(x, 0.0, inline_plan.get());
    ++inline_iterations;
    inline_planning_s += inline_plan->planning_ms * 1e-3;
    monitor->AddPlanningTime(inline_plan->planning_ms);
  }

  void OnImu(const SensorSample& part, std::int64_t stamp_us) override {
    if (bc.lock_step && have_estimate && stamp_us <= last_leg_us) return;  // resent
    sample.gyro = part.gyro;
    sample.accel = part.accel;
    sample.contact = part.contact;
    have_imu = true;
    ++report.imu_received;
  }

  void OnMocap(const SensorSample& part, bool box_valid, std::int64_t stamp_us) override {
    if (bc.lock_step && have_estimate && stamp_us <= last_leg_us) return;  // resent
    for (SensorSample* s : {&sample, &mocap}) {
      s->mocap = true;
      s->mocap_position = part.mocap_position;
      s->mocap_quat = part.mocap_quat;
      if (box_valid) s->box_position = part.box_position;
    }
    have_mocap = true;
    ++report.mocap_received;
  }

  // A goal from the transport (GoalSequence::Navigate: walk there and stand): applied at once
  // when planning inline, else handed to the planner thread, which applies the newest one before
  // its next iteration (the task is its own then).
  void OnGoal(double x, double y) override {
    ++report.goals_received;
    if (bc.lock_step) return ApplyGoal(x, y);
    goal_mailbox.back() = {x, y};
    goal_mailbox.Publish();
  }
  void ApplyGoal(double x, double y) { stack.task->mutable_goals().Navigate(x, y); }

  void OnOperator(OperatorCommand command) override {
    switch (command) {
      case OperatorCommand::kDamp:
        supervisor.RequestDamp(Now());
        break;
      case OperatorCommand::kStop:
        supervisor.RequestStop(Now());
        break;
      case OperatorCommand::kResume:
        supervisor.RequestResume();
        break;
    }
  }

  // The estimated root pose to the transport, every 1/estimate_rate_hz of robot time.
  void SendEstimate() {
    const double rate = bc.controller.estimate_rate_hz;
    if (rate <= 0 || sample.time < next_estimate_s) return;
    next_estimate_s = sample.time + 1.0 / rate - 1e-9;
    const Eigen::Quaterniond& a = estimator.attitude();
    const double quat[4] = {a.w(), a.x(), a.y(), a.z()};
    transport->SendEstimate(estimator.position().data(), quat, ToMicros(sample.time));
    ++report.estimates_published;
  }

  // Hands the newest estimate to the planner (epoch 0 outside running).
  void PublishEstimate() {
    if (!have_estimate) return;
    StateSample& x = bc.lock_step ? inline_state : planner->states().back();
    estimator.State(x.qpos.data(), x.qvel.data());
    x.time = sample.time;
    x.epoch = supervisor.mode() == SafetyMode::kRunning ? epoch : 0;
    std::copy(q_init.begin(), q_init.end(), x.q_init.begin());
    if (bc.lock_step)
      PlanInline(x);
    else
      planner->states().Publish();
  }

  // The newest plan's root paths to the transport, every 1/plan_rate_hz of robot time.
  void SendPlan(const PlanSample& p) {
    const double rate = bc.controller.plan_rate_hz;
    if (rate <= 0 || p.iteration == plan_iteration_sent || sample.time < next_plan_send_s) return;
    const RootPaths paths = p.paths();
    if (paths.samples == 0) return;
    next_plan_send_s = sample.time + 1.0 / rate - 1e-9;
    plan_iteration_sent = p.iteration;
    transport->SendPlan(paths, ToMicros(p.state_time));
    ++report.plans_published;
  }

  void PublishTargets(const PdCommand& c) {
    const int n = bc.controller.corrupt_every;
    if (n > 0 && (report.targets_published + 1) % n == 0) {  // fault injection
      PdCommand bad = c;
      bad.q_des[report.targets_published % layout.joints()] = std::nan("");
      transport->SendTargets(bad, ToMicros(sample.time), report.targets_published);
      ++report.targets_corrupted;
    } else {
      transport->SendTargets(c, ToMicros(sample.time), report.targets_published);
    }
    ++report.targets_published;
  }

  void PublishStatus(double now) {
    ControllerStatus s;
    s.timestamp_us = ToMicros(now);
    s.mode = static_cast<int>(supervisor.mode());
    s.reason = supervisor.transitions().empty() ? "" : supervisor.transitions().back().reason;
    s.planning_rate_hz = report.planning_rate_hz;
    s.iterations = Iterations();
    s.overruns = planner ? planner->overruns() : 0;
    s.rejected = report.rejected();
    s.phase = phase;
    s.phases_completed = completed;
    s.last_error = report.last_error;
    s.has_goal = have_goal;
    s.final_goal = final_goal;
    transport->SendStatus(s);
  }

  void ControlStep(double now) {
    const bool have_state = have_estimate;
    const bool stale = !state_watchdog.fed() || state_watchdog.Expired(now);
    double q_est[4] = {1, 0, 0, 0};
    if (have_estimate)
      for (int i = 0; i < 4; ++i) q_est[i] = estimator.attitude().coeffs()[(i + 3) % 4];
    const bool tilted = have_state && Tilted(q_est, bc.safety.tilt_max_rad);
    const SafetyMode before = supervisor.mode();
    const SafetyMode mode = supervisor.Update(now, have_state, stale, tilted);
    if (mode != before) {
      const SafetyTransition& t = supervisor.transitions().back();
      if (log) {
        log << t.time << "," << ModeName(t.from) << "," << ModeName(t.to) << "," << t.reason
            << "\n";
        log.flush();
      }
      if (mode == SafetyMode::kRunning) {
        if (before != SafetyMode::kWaiting) ResetEstimator();  // resume: re-anchor to mocap
        ++epoch;
        std::copy(sample.q.begin(), sample.q.begin() + q_init.size(), q_init.begin());
      }
      PublishEstimate();
      PublishStatus(now);
    }
    switch (mode) {
      case SafetyMode::kWaiting:
        return;
      case SafetyMode::kRunning: {
        if (!bc.lock_step) planner->plans().Fetch();
        const PlanSample& p = bc.lock_step ? *inline_plan : planner->plans().front();
        const bool planned = p.iteration >= 0;  // the initial plan knows no goal yet
        const bool changed = p.phase != phase || p.completed != completed ||
                             (planned && (!have_goal || p.final_goal != final_goal));
        phase = p.phase;
        completed = p.completed;
        if (planned) {
          final_goal = p.final_goal;
          have_goal = true;
        }
        if (changed) PublishStatus(now);  // the robot logs the phase and goal before these targets
        if (p.epoch == epoch) SendPlan(p);
        PdCommand c;
        const double lead = config.planner.compensation.command_lead_s();
        // The robot's time now: the state's, plus the wall time since it came (lock step: the
        // robot waits for this answer, so its time is the state's).
        const double robot_time = sample.time + (bc.lock_step ? 0.0 : now - last_state_wall);
        if (p.epoch == epoch)
          p.plan.Evaluate(robot_time + lead, c.q_des.data());
        else
          std::copy(q_init.begin(), q_init.end(), c.q_des.begin());
        c.kp = kp;
        c.kd = kd;
        report.joints_clamped += clamp.Apply(&c);
        report.torques_limited += torque.Apply(&c, sample.q.data(), sample.qd.data());
        last_command = c;
        PublishTargets(c);
        return;
      }
      case SafetyMode::kHold:
        PublishTargets(last_command);
        return;
      case SafetyMode::kDamping:
      case SafetyMode::kStopped:
        PublishTargets(DampingCommand(bc.safety.damping_kd));
        return;
    }
  }

  ControllerReport Run(const std::atomic<bool>* stop, const std::string& transitions_csv,
                       RunLog* log_to) {
    run_log = log_to;
    if (!transitions_csv.empty()) {
      log.open(transitions_csv);
      if (!log) throw IoError("cannot write '" + transitions_csv + "'");
      log << "time_s,from,to,reason\n";
      log.flush();
    }
    StateSample init;
    init.qpos = qpos;
    init.qvel = qvel;
    init.epoch = 0;
    init.q_init = q_init;
    // The robot's clock for the planner thread's latency (state time -> plan published): the
    // newest state's time plus the wall time since it came.
    planner = std::make_unique<PlannerThread>(
        *stack.planner, *stack.task, config.planner.rate_hz, init,
        [this] { return robot_clock_offset.load(std::memory_order_relaxed) + Now(); });
    // Delay compensation: the given latency and actuation delay, plus the measured latency if
    // measure_latency, are predicted over; commands go out actuation_delay_s early.
    planner->set_compensation(config.planner.compensation, stack.model.get(), config.planner.dt);
    planner->set_between_iterations([this] {
      if (goal_mailbox.Fetch()) ApplyGoal(goal_mailbox.front()[0], goal_mailbox.front()[1]);
      if (planned_mailbox.Fetch()) planner_model->Apply(planned_mailbox.front());
    });
    if (bc.lock_step) {  // the planner runs inline on this thread (PlanInline)
      inline_state = init;
      inline_plan = std::make_unique<PlanSample>(stack.planner->plan(), PathValues(*stack.planner));
      inline_planner = std::make_unique<EpochPlanner>(*stack.planner, *stack.task);
      inline_planner->set_compensation(config.planner.compensation, stack.model.get(),
                                       config.planner.dt);
    }
    wall0 = Clock::now();
    if (!bc.lock_step) planner->Start();

    const double period = 1.0 / bc.controller.control_rate_hz;
    const double status_period = 1.0 / bc.controller.status_rate_hz;
    double next_tick = 0, next_status = 0, stop_until = -1;
    for (;;) {
      const double now = Now();
      if (stop && stop->load() && supervisor.mode() != SafetyMode::kStopped) {
        report.interrupted = true;
        supervisor.RequestStop(now);
      }
      if (bc.controller.duration_s > 0 && now >= bc.controller.duration_s &&
          supervisor.mode() != SafetyMode::kStopped)
        supervisor.RequestStop(now);
      if (now >= next_tick) {
        ControlStep(now);
        next_tick = std::max(next_tick + period, now - period);
        report.planning_rate_hz = PlanningRate();
        if (planner->failed()) supervisor.RequestStop(now);  // Stop() below rethrows the error
      }
      if (now >= next_status) {
        PublishStatus(now);
        next_status = now + status_period;
      }
      if (supervisor.mode() == SafetyMode::kStopped) {
        // Keep sending damping for a moment so the robot gets it, then exit.
        if (stop_until < 0) stop_until = now + 0.1;
        if (now >= stop_until) break;
      }
      transport->Poll(std::max(0.0, std::min(next_tick, next_status) - Now()), *this);
    }
    PublishStatus(Now());
    planner->Stop();
    report.final_mode = supervisor.mode();
    report.transitions = supervisor.transitions();
    report.iterations = Iterations();
    report.overruns = planner->overruns();
    report.planning_rate_hz = PlanningRate();
    report.wall_s = Now();
    if (identifier) {
      const IdentifyEstimate& e = identifier->estimate();
      for (int p = 0; p < kIdentifiedParameters; ++p)
        if (e.estimated[p])
          report.identified.push_back(IdentifiedValue{IdentifiedParameterName(p), e.identified[p],
                                                      e.mean[p], e.std[p], e.prior_std[p],
                                                      std::nan("")});
    }
    if (core) {
      if (!bc.lock_step)
        for (double ms : planner->iteration_ms()) monitor->AddPlanningTime(ms);
      RunSummary& out = report.summary.emplace(monitor->Finish());
      out.iterations = Iterations();
      out.threads = stack.planner->threads();
      out.rollouts_per_step = stack.planner->rollouts_per_iteration();
      if (cost) out.closed_loop_cost = cost->total();
      if (!bc.lock_step)
        out.realtime = RealtimeStatsOf(*planner, Now() - core_wall0, out.sim_time_s, control_steps,
                                       stale_steps);
    }
    return report;
  }

  // The loop core on the estimate, from the first one on: each new estimate is one pass (after
  // its answer, in lock step); at each control tick of the robot's time the monitor scores the
  // estimate and the log gets its row, with the targets sent. The core never ends the run (not
  // on a fall, not at the goal: the safety layer decides). Lock step: the closed-loop cost of
  // the estimate too (the task's references are this thread's then).
  void StartCore() {
    monitor.emplace(config.run, TaskScoring(config), config.planner.seed, view);
    core_wall0 = Now();
    if (bc.lock_step)
      cost =
          std::make_unique<ClosedLoopCost>(stack.model.get(), stack.task->cost(), estimate_map,
                                           config.planner.dt, config.planner.horizon, sample.time);
    row_u.resize(stack.model->nu);
    PlantLoopParts parts;
    parts.before_step = [](long) { return true; };  // the estimate is new
    parts.status = [this] {
      // The plans' final goal once there is a plan (a goal from the transport moves it).
      return CommandStatus{phase, completed, CorePlan().planning_ms,
                           have_goal ? &final_goal : nullptr};
    };
    parts.tick = [this](long tick) {
      AddCost();
      if (!bc.lock_step && tick > 0) {
        ++control_steps;
        if (CorePlan().iteration == tick_iteration) ++stale_steps;  // a period-old plan
      }
      tick_iteration = CorePlan().iteration;
      return true;
    };
    parts.row = [this] {
      LogRow row = MakeLogRow(view_data.get(), CorePlan(), row_u.data(), nullptr);
      row.phase = phase;
      row.ctrl = last_command.q_des.data();  // what was sent, after the safety layer
      return row;
    };
    parts.step = [this] { AddCost(); };  // the robot steps on its own
    PlantLoopSettings loop;
    loop.period_s = 1.0 / config.planner.rate_hz;
    loop.duration_s = std::numeric_limits<double>::infinity();
    loop.bounded = false;
    core.emplace(view, *monitor, loop, std::move(parts), run_log, nullptr, nullptr);
  }
  // The plan in force (this thread's copy).
  const PlanSample& CorePlan() const {
    return bc.lock_step ? *inline_plan : planner->plans().front();
  }
  void AddCost() {
    if (cost) cost->AddIfDue(view_data.get(), CorePlan().state_time);
  }

  RunConfig config;
  const BridgeConfig& bc;
  PlanningStack stack;
  std::unique_ptr<ControllerTransport> transport;
  StateEstimator estimator;
  double next_estimate_s = -1e300;   // robot time of the next SendEstimate
  double next_plan_send_s = -1e300;  // and of the next SendPlan
  long plan_iteration_sent = -2;     // the iteration SendPlan sent last
  TripleBuffer<std::array<double, 2>> goal_mailbox{std::array<double, 2>{}};  // OnGoal -> planner
  SafetySupervisor supervisor;
  Watchdog state_watchdog;
  JointLimitClamp clamp;
  TorqueLimit torque;
  RobotDescription layout;
  DataPtr view_data{mj_makeData(stack.model.get())};  // the estimate (UpdateView)
  RobotStateView view{stack.model.get(), view_data.get(), layout};
  std::optional<RunMonitor> monitor;
  StateMap estimate_map{stack.model.get()};  // the estimate is in the planner's layout
  std::unique_ptr<ClosedLoopCost> cost;      // lock step
  double core_wall0 = 0;                     // Now() at the first estimate
  long control_steps = 0, stale_steps = 0;   // wall clock: the core's ticks after the first
  long tick_iteration = -2;                  // the plan in force at the core's last tick
  std::vector<double> row_u;                 // MakeLogRow's plan values
  RunLog* run_log = nullptr;
  std::optional<PlantLoop> core;  // from the first estimate on
  Clock::time_point wall0 = Clock::now();

  SensorSample sample, mocap;
  bool have_imu = false, have_mocap = false, have_estimate = false;
  double last_state_wall = 0;
  std::atomic<double> robot_clock_offset{0};  // robot time - Now() at the newest state
  std::vector<double> qpos, qvel;
  std::vector<double> q_init;  // joint targets at the start of the running epoch (nu)
  PdCommand last_command;
  long epoch = 0;
  std::ofstream log;
  ControllerReport report;

  long Iterations() const {
    return bc.lock_step ? inline_iterations : (planner ? planner->iterations() : 0);
  }
  // Iterations per second of planning time (lock step) or of the thread's running time.
  double PlanningRate() const {
    if (!bc.lock_step) return planner->rate_hz();
    return inline_planning_s > 0 ? inline_iterations / inline_planning_s : 0;
  }

  std::array<double, kMaxJoints> kp{}, kd{};  // sent with the targets (BridgeGains)
  std::unique_ptr<PlannerThread> planner;
  int phase = 0, completed = 0;  // of the newest plan
  bool have_goal = false;        // final_goal: of the newest plan (once there is one)
  std::array<double, 2> final_goal{};
  // bridge.lock_step: the planner inline.
  StateSample inline_state;
  std::unique_ptr<PlanSample> inline_plan;
  std::unique_ptr<EpochPlanner> inline_planner;
  long inline_iterations = 0;
  // identify.enabled
  ModelPtr identify_model;
  std::unique_ptr<ModelIdentifier> identifier;  // the running epoch's
  long identify_epoch = 0;
  std::vector<double> identify_qpos, identify_qvel;
  std::unique_ptr<IdentifiedPlannerModel> planner_model;  // identify.plan_on_estimate
  TripleBuffer<PlannedParameters> planned_mailbox{{}};
  std::int64_t last_leg_us = -1;  // the newest valid leg_control_data's stamp
  double next_plan_s = 0, inline_planning_s = 0;
};

ControllerNode::ControllerNode(const RunConfig& config) : impl_(std::make_unique<Impl>(config)) {}
ControllerNode::~ControllerNode() = default;

ControllerReport ControllerNode::Run(const std::atomic<bool>* stop,
                                     const std::string& transitions_csv, RunLog* log) {
  return impl_->Run(stop, transitions_csv, log);
}

const mjModel* ControllerNode::model() const { return impl_->stack.model.get(); }

}  // namespace wbmppi
