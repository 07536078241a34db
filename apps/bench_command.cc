// `wbmppi bench`: planner iteration rate and efficiency against raw mj_step throughput.
#include <cstdio>
#include <string>
#include <vector>

#include "commands.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/log_reader.h"
#include "wbmppi/eval/planner_benchmark.h"
#include "wbmppi/eval/step_profile.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/plant/scene.h"
#include "wbmppi/plant/state_map.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi::app {

namespace {

// The task of the config, reduced to its first trot phase (the flat-walk workload), if it has one,
// with the cost terms that count in that phase: a term limited to other phases is dropped, and one
// that counts in it counts in the reduced task's only phase.
WalkTaskConfig TrotTask(WalkTaskConfig task) {
  for (std::size_t i = 0; i < task.goals.size(); ++i) {
    if (task.goals[i].gait != GaitKind::kTrot) continue;
    task.goals = {task.goals[i]};
    std::vector<WalkCostTerm> kept;
    for (WalkCostTerm term : task.costs) {
      if (!term.CountsIn(static_cast<int>(i))) continue;
      term.phases.clear();
      kept.push_back(term);
    }
    task.costs = kept;
    break;
  }
  return task;
}

void PrintHeader() {
  std::printf("%-19s %8s %7s %7s %5s %-7s %7s %9s %9s %9s %12s %12s %6s\n", "algorithm", "rollouts",
              "samples", "horizon", "knots", "interp", "threads", "rate_hz", "p50_ms", "p99_ms",
              "raw_steps/s", "plan_steps/s", "effic");
}

void PrintRow(const BenchmarkResult& r) {
  std::printf("%-19s %8d %7d %7d %5d %-7s %7d %9.1f %9.2f %9.2f %12.0f %12.0f %6.3f\n",
              r.algorithm.c_str(), r.rollouts, r.samples, r.horizon, r.knots,
              r.interpolation.c_str(), r.threads, r.rate_hz, r.iteration_ms_p50, r.iteration_ms_p99,
              r.raw_steps_per_s, r.planner_steps_per_s, r.efficiency);
  std::fflush(stdout);
}

// Every `every`-th state of RUN_DIR/log.csv, a run of this config, in the planner model's layout
// (the log holds the plant's states: state_map.h), each with the controls logged beside it.
struct LoggedStarts {
  std::vector<PlanningStart> starts;
  std::vector<std::vector<double>> ctrls;  ///< nu each
};

LoggedStarts StartsFromLog(const BenchOptions& o, const RunConfig& config, const mjModel* model) {
  const ModelPtr plant =
      LoadScene(config.model.plant, "plant", config.scene, KeyframeXml(config.model.keyframes));
  const StateMap map(plant.get(), model);
  const std::vector<LoggedState> rows = ReadLog(o.states + "/log.csv", plant.get());
  if (rows.empty()) throw ConfigError("--states: '" + o.states + "/log.csv' has no rows");
  LoggedStarts out;
  for (std::size_t i = 0; i < rows.size(); i += o.every) {
    PlanningStart s;
    s.time = rows[i].time;
    s.qpos.resize(model->nq);
    s.qvel.resize(model->nv);
    map.Map(rows[i].qpos.data(), rows[i].qvel.data(), s.qpos.data(), s.qvel.data());
    out.starts.push_back(std::move(s));
    out.ctrls.push_back(rows[i].ctrl);
  }
  return out;
}

// The planner's iterations from the logged states, each once, in order.
BenchmarkResult BenchOnStates(const BenchOptions& o, const RunConfig& config, const mjModel* model,
                              const std::vector<const mjModel*>& robust) {
  const LoggedStarts logged = StartsFromLog(o, config, model);
  const std::unique_ptr<TaskProgram> task = MakeTaskProgram(model, config, config.planner.horizon);
  return MeasurePlannerOnStates(model, *task, config.planner, logged.starts,
                                logged.ctrls.front().data(), robust);
}

// `--stages`: the step profile of the planner model from the logged states (each once, its logged
// controls held) or from the config's keyframe (`iterations` times, its controls held).
int BenchStages(const BenchOptions& o, const RunConfig& config, const mjModel* model) {
  LoggedStarts s;
  int repeats = 1;
  std::string from;
  if (!o.states.empty()) {
    s = StartsFromLog(o, config, model);
    from = std::to_string(s.starts.size()) + " states of " + o.states + "/log.csv";
  } else {
    const int key = KeyframeId(model, config.model.keyframe, "the planner");  // throws first
    mjData* d = mj_makeData(model);
    mj_resetDataKeyframe(model, d, key);
    s.starts.push_back({d->time, std::vector<double>(d->qpos, d->qpos + model->nq),
                        std::vector<double>(d->qvel, d->qvel + model->nv)});
    s.ctrls.emplace_back(d->ctrl, d->ctrl + model->nu);
    mj_deleteData(d);
    repeats = o.iterations;
    from = "the keyframe '" + config.model.keyframe + "', " + std::to_string(repeats) + " times";
  }
  const int horizon = config.planner.horizon;
  const StepProfile p = ProfileSteps(model, s.starts, s.ctrls, horizon, repeats);
  if (o.json) {
    std::printf("%s\n", ToJson(p).c_str());
    return 0;
  }
  std::printf(
      "where a step of the planner model goes: %ld steps (rollouts of %d from %s), one "
      "thread, MuJoCo's stage timers\n",
      p.steps, horizon, from.c_str());
  const auto row = [&p](const char* stage, double us) {
    std::printf("  %-28s %9.2f us %6.1f %%\n", stage, us, 100.0 * us / p.step_us);
  };
  row("mj_step", p.step_us);
  row("  position", p.position_us);
  row("    kinematics", p.kinematics_us);
  row("    inertia, factorisation", p.inertia_us);
  row("    collision", p.collision_us);
  row("    constraint rows", p.make_us);
  row("  velocity", p.velocity_us);
  row("  actuation", p.actuation_us);
  row("  acceleration", p.acceleration_us);
  row("  constraint solver", p.constraint_us);
  row("  integration", p.integration_us);
  std::printf("  per step: %.2f contacts, %.1f constraint rows, %.2f solver iterations\n",
              p.contacts, p.rows, p.solver_iterations);
  return 0;
}

}  // namespace

int BenchCommand(const BenchOptions& o) {
  RunConfig config = LoadRunConfig(o.config, o.sets);
  ModelPtr model = LoadPlannerModel(config);
  if (o.stages) {
    if (o.table)
      throw ConfigError("--stages profiles the config's planner model only: leave out --table");
    return BenchStages(o, config, model.get());
  }
  RunConfig trot = config;  // the task of the config's kind, a walk reduced to its trot phase
  trot.task = TrotTask(config.task);
  const std::vector<ModelPtr> robust = MakeRolloutModels(model.get(), config);
  const std::vector<const mjModel*> robust_ptrs = ModelPointers(robust);

  if (!o.states.empty()) {
    if (o.table) throw ConfigError("--states plans the config's planner only: leave out --table");
    const BenchmarkResult r = BenchOnStates(o, config, model.get(), robust_ptrs);
    if (o.json) {
      std::printf("%s\n", ToJson(r).c_str());
    } else {
      PrintHeader();
      PrintRow(r);
    }
    return 0;
  }

  std::vector<MppiConfig> grid;
  if (o.table) {
    for (int n : {10, 30, 100})
      for (int t : {20, 40, 80})
        for (int threads : {1, 2}) {
          MppiConfig c = config.planner;
          c.samples = n;
          c.horizon = t;
          c.threads = threads;
          grid.push_back(c);
        }
  } else {
    grid.push_back(config.planner);
  }
  if (!o.json) PrintHeader();
  for (const MppiConfig& c : grid) {
    const std::unique_ptr<TaskProgram> task = MakeTaskProgram(model.get(), trot, c.horizon);
    const BenchmarkResult r =
        MeasurePlanner(model.get(), task->cost(), c, o.iterations, 5, robust_ptrs);
    if (o.json) {
      std::printf("%s\n", ToJson(r).c_str());
      std::fflush(stdout);
    } else {
      PrintRow(r);
    }
  }
  return 0;
}

}  // namespace wbmppi::app
