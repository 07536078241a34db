#include "wbmppi/loop/closed_loop.h"

#include <chrono>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/eval/run_monitor.h"
#include "wbmppi/loop/closed_loop_cost.h"
#include "wbmppi/loop/observation_delay.h"
#include "wbmppi/loop/state_predictor.h"

namespace wbmppi {

namespace {
constexpr int kDelayParameter = static_cast<int>(IdentifiedParameter::kDelay);
}  // namespace

std::vector<std::string> LogExtraColumns(const RunConfig& config) {
  std::vector<std::string> out;
  if (!config.identify.enabled) return out;
  for (int p = 0; p < kIdentifiedParameters; ++p) {
    if (!config.identify.Estimates(p)) continue;
    out.push_back(std::string("id_") + IdentifiedParameterName(p));
    out.push_back(std::string("id_") + IdentifiedParameterName(p) + "_std");
  }
  return out;
}

ClosedLoop::ClosedLoop(const RunConfig& config, const LoopSettings& settings)
    : config_(config),
      settings_(settings),
      plant_(PlantSetupOf(config)),
      stack_(BuildPlanningStack(config, plant_, settings.max_horizon)),
      seen_(std::make_unique<MappedState>(*stack_.from_plant)),
      clock_(plant_.timestep(), settings.max_lag_s) {
  if (config.estimator.enabled)
    estimation_ = std::make_unique<EstimationLoop>(
        plant_.model(), plant_.robot(), stack_.model.get(),
        RobotDescription::FromModel(stack_.model.get(), config.robot, "planner",
                                    config.task.object_body()),
        *stack_.from_plant, config.estimator, plant_.data());
  if (config.identify.enabled) {
    if (estimation_) RequireIdentifiableEstimate(stack_.from_plant->identity());
    ModelPtr model = LoadPlantModel(PlantSetupOf(config));
    identifier_ = std::make_unique<ModelIdentifier>(model.get(), plant_.robot().root_body,
                                                    config.identify, plant_.data()->ctrl,
                                                    /*reads_estimate=*/estimation_ != nullptr);
    const mjData* d = plant_.data();
    identifier_->Reset(estimation_ ? estimation_->qpos() : d->qpos,
                       estimation_ ? estimation_->qvel() : d->qvel, d->time);
    if (config.identify.plan_on_estimate)
      planner_model_ =
          std::make_unique<IdentifiedPlannerModel>(*stack_.planner, config.robot, config.identify);
  }
  if (settings.clock == LoopClock::kWallClock) {
    const StateView first = Source();
    StateSample initial;
    initial.time = plant_.time();
    initial.qpos.assign(first.qpos, first.qpos + stack_.model->nq);
    initial.qvel.assign(first.qvel, first.qvel + stack_.model->nv);
    const double sim0 = plant_.time();
    // Latency: the state's time to the plan being available, both on the plant clock.
    planner_thread_ =
        std::make_unique<PlannerThread>(*stack_.planner, *stack_.task, config.planner.rate_hz,
                                        initial, [this, sim0] { return sim0 + clock_.Elapsed(); });
    planner_thread_->set_compensation(config.planner.compensation, stack_.model.get(),
                                      config.planner.dt);
  }
}

ClosedLoop::~ClosedLoop() = default;

IdentificationStats ClosedLoop::IdentificationSummary(double step_ms_total) const {
  IdentificationStats out;
  const IdentifyEstimate& e = identifier_->estimate();
  const PerturbConfig& truth = config_.plant.perturb;
  const double plant[kIdentifiedParameters] = {
      truth.payload_kg,
      truth.kp_scale,
      truth.floor_friction >= 0 ? truth.floor_friction
                                : identifier_->nominal(static_cast<int>(
                                      IdentifiedParameter::kFloorFriction)),  // the model's
      truth.actuation_delay_s,
      truth.payload_offset[0],
      truth.payload_offset[1]};
  for (int p = 0; p < kIdentifiedParameters; ++p) {
    if (!e.estimated[p]) continue;
    out.parameters.push_back(IdentifiedValue{IdentifiedParameterName(p), e.identified[p], e.mean[p],
                                             e.std[p], e.prior_std[p], plant[p]});
  }
  out.windows = e.windows;
  out.step_ms_mean = e.windows > 0 ? step_ms_total / e.windows : 0;
  return out;
}

StateView ClosedLoop::Source() {
  if (estimation_) return StateView{estimation_->qpos(), estimation_->qvel()};
  const mjData* d = plant_.data();
  seen_->Set(d->qpos, d->qvel);
  return StateView{seen_->qpos(), seen_->qvel()};
}

RunSummary ClosedLoop::Run(RunLog* log, const ProgressFn& progress, const std::atomic<bool>* stop,
                           const LoopHooks& hooks) {
  const RunSettings& rs = config_.run;
  const bool bounded = settings_.bounded;
  const double duration = bounded ? rs.duration_s : std::numeric_limits<double>::infinity();
  const double period = 1.0 / config_.planner.rate_hz;
  RunMonitor monitor(rs, stack_.task->scoring(), config_.planner.seed, plant_.state());
  RunSummary& s = monitor.summary();
  s.threads = stack_.planner->threads();
  s.rollouts_per_step = stack_.planner->rollouts_per_iteration();
  const mjData* d = plant_.data();
  const double t_start = d->time;
  const mjModel* pm = stack_.model.get();
  const int nq = pm->nq, nv = pm->nv;
  std::vector<double> u(plant_.model()->nu);
  double est[10];

  // The planner sees the estimate or the truth (both in its model's layout),
  // plant.perturb.state_delay_s late.
  const int delay = plant_.state_delay_steps();
  const StateView first = Source();
  ObservationDelay observed(delay, nq, nv, first.qpos, first.qvel);
  auto planner_state = [&] {
    return delay ? StateView{observed.qpos(), observed.qvel()} : Source();
  };
  // Delay compensation: commands go out the known actuation delay early; the state the planner
  // plans from is predicted ahead (lock step: the given latency and actuation delay, as the
  // planning latency is zero; the planner thread adds the measured latency).
  const CompensationConfig& comp = config_.planner.compensation;
  double lead = comp.command_lead_s();
  double ahead = comp.given_ahead_s();
  // identify.plan_on_estimate with the delay estimated: the identified delay replaces the
  // compensation's (lock step: commands lead by it, the planner plans that far ahead).
  const bool plan_delay = planner_model_ && config_.identify.Plans(kDelayParameter);
  auto identified_delay = [&] {
    const IdentifyEstimate& e = identifier_->estimate();
    const double delay = e.planned[kDelayParameter];
    lead = delay;
    ahead = (comp.enabled ? comp.latency_s : 0.0) + delay;
  };
  double identify_ms = 0;
  double id_log[2 * kIdentifiedParameters];
  std::unique_ptr<StatePredictor> predictor;
  std::unique_ptr<ClosedLoopCost> cost;
  PlanSample inline_step(stack_.planner->plan());
  PlannerThread* thread = planner_thread_.get();
  if (!thread) {
    if (comp.enabled || plan_delay)
      predictor = std::make_unique<StatePredictor>(pm, comp.step_s(config_.planner.dt));
    cost = std::make_unique<ClosedLoopCost>(pm, stack_.task->cost(), *stack_.from_plant,
                                            config_.planner.dt, config_.planner.horizon, t_start);
    inline_step.state_time = t_start;
  }
  const PlanSample* current = &inline_step;
  if (thread && planner_model_) {  // the planner's model changes between its iterations
    std::function<void()> user = thread->between_iterations();
    thread->set_between_iterations([this, user] {
      if (user) user();
      if (planned_.Fetch()) planner_model_->Apply(planned_.front());
    });
  }
  if (thread) {
    clock_.Start();
    thread->Start();
  }
  const double t_end = t_start + duration;
  bool fresh = false;  // wall clock: a new plan has arrived since the last control step
  PlantLoopParts parts;
  parts.before_step = [&](long pass) {
    if (!thread) return true;  // lock step: no clock, the planner plans at the ticks
    if (thread->failed()) return false;
    clock_.WaitForStep(pass);
    if (thread->plans().Fetch()) fresh = true;
    current = &thread->plans().front();
    return true;
  };
  parts.status = [&] {
    return CommandStatus{current->phase, current->completed, current->planning_ms, nullptr};
  };
  parts.tick = [&](long tick) {
    if (thread && tick > 0) {
      ++control_steps_;
      if (!fresh) ++stale_steps_;  // no new plan since the last step: it runs on that one's
      fresh = false;
    }
    if (!thread) {
      const StateView x = planner_state();
      const auto t0 = std::chrono::steady_clock::now();
      PlanStepAhead(predictor.get(), ahead, *stack_.task, *stack_.planner, x.qpos, x.qvel, d->time,
                    &inline_step);
      inline_step.state_time = d->time;
      inline_step.planning_ms =
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      monitor.AddPlanningTime(inline_step.planning_ms);
    }
    if (cost) cost->AddIfDue(d, current->state_time);
    return true;
  };
  parts.row = [&] {
    if (estimation_) estimation_->RootState(est);
    LogRow row = MakeLogRow(d, *current, u.data(), estimation_ ? est : nullptr);
    row.applied = plant_.next_applied_ctrl();
    if (identifier_) {
      const IdentifyEstimate& e = identifier_->estimate();
      int n = 0;
      for (int p = 0; p < kIdentifiedParameters; ++p) {
        if (!e.estimated[p]) continue;
        id_log[n++] = e.mean[p];
        id_log[n++] = e.std[p];
      }
      row.extra = id_log;
    }
    return row;
  };
  parts.step = [&] {
    if (hooks.run_step && !hooks.run_step()) return;
    plant_.Step(current->plan, lead);
    if (cost && d->time < t_end - 1e-9) cost->AddIfDue(d, current->state_time);
    if (estimation_) estimation_->AfterStep(plant_.model(), d);
    if (identifier_) {
      const auto t0 = std::chrono::steady_clock::now();
      const bool changed =
          identifier_->Step(plant_.sent_ctrl(), estimation_ ? estimation_->qpos() : d->qpos,
                            estimation_ ? estimation_->qvel() : d->qvel, d->time);
      identify_ms +=
          std::chrono::duration<double, std::milli>(std::chrono::steady_clock::now() - t0).count();
      if (changed && planner_model_) {
        if (thread) {  // the planner thread applies it before its next iteration
          planned_.back() = identifier_->planned();
          planned_.Publish();
        } else {
          planner_model_->Apply(identifier_->planned());
          if (plan_delay) identified_delay();
        }
      }
    }
    if (delay) {
      const StateView now = Source();
      observed.Push(now.qpos, now.qvel);
    }
    if (thread) {
      StateSample& x = thread->states().back();
      x.time = d->time;
      const StateView ps = planner_state();
      std::copy(ps.qpos, ps.qpos + nq, x.qpos.begin());
      std::copy(ps.qvel, ps.qvel + nv, x.qvel.begin());
      thread->states().Publish();
    }
    if (hooks.after_step) hooks.after_step(d, *current);
  };
  PlantLoopSettings loop;
  loop.period_s = period;
  loop.duration_s = duration;
  loop.bounded = bounded;
  loop.stop_on_fall = rs.stop_on_fall;
  loop.stop_at_ticks = !thread;  // lock step stops at a tick: every row has its period and score
  RunPlantLoop(plant_.state(), monitor, loop, parts, log, progress, stop);

  if (!thread) {
    RunSummary out = monitor.Finish();
    if (out.fell && rs.stop_on_fall) cost->ChargeRemaining(t_end);
    out.closed_loop_cost = cost->total();
    if (estimation_) out.estimation = estimation_->Stats();
    if (identifier_) out.identification = IdentificationSummary(identify_ms);
    return out;
  }
  const double wall = clock_.Elapsed();
  thread->Stop();  // rethrows an error raised on the planner thread
  for (double ms : thread->iteration_ms()) monitor.AddPlanningTime(ms);
  RunSummary out = monitor.Finish();
  out.iterations = thread->iterations();
  out.realtime = RealtimeStatsOf(*thread, wall, d->time - t_start, control_steps_, stale_steps_);
  if (estimation_) out.estimation = estimation_->Stats();
  if (identifier_) out.identification = IdentificationSummary(identify_ms);
  return out;
}

}  // namespace wbmppi
