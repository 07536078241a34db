// The loop core (RunPlantLoop) with parts that count what they are asked: the schedule of control
// ticks, where a run ends (its duration, the goal, a stop request) and which rows are logged.
#include "wbmppi/loop/plant_loop.h"

#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "wbmppi/config/run_config.h"
#include "wbmppi/loop/planning_stack.h"

namespace wbmppi {
namespace {

const std::string kWalk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";

// The walk's plant holding its keyframe's targets (it stands), and parts that record every call.
struct Recorder {
  RunConfig config;
  SimulatedPlant plant;
  RunMonitor monitor;
  Plan hold;
  std::vector<long> passes, ticks;
  std::vector<double> tick_times, step_times;
  int phase = 0, completed = 0;
  long stop_at_pass = -1;  // before_step returns false at this pass
  std::atomic<bool> stop{false};
  long request_stop_at_tick = -1;  // sets `stop` during this tick

  explicit Recorder(const std::vector<std::string>& sets)
      : config(LoadRunConfig(kWalk, sets)),
        plant(PlantSetupOf(config)),
        monitor(config.run, TaskScoring(config), config.planner.seed, plant.state()),
        hold(SplineBasis(Interpolation::kZero, {0.0}), plant.model()->nu) {
    for (int i = 0; i < plant.model()->nu; ++i) hold.knot_values()[i] = plant.data()->ctrl[i];
  }

  PlantLoopParts Parts() {
    PlantLoopParts p;
    p.before_step = [this](long pass) {
      passes.push_back(pass);
      return pass != stop_at_pass;
    };
    p.status = [this] { return CommandStatus{phase, completed, 0.0, nullptr}; };
    p.tick = [this](long tick) {
      ticks.push_back(tick);
      tick_times.push_back(plant.time());
      if (tick == request_stop_at_tick) stop = true;
      return true;
    };
    p.row = [this] {
      LogRow row;
      row.time = plant.time();
      return row;
    };
    p.step = [this] {
      hold.set_start_time(plant.time());
      plant.Step(hold);
      step_times.push_back(plant.time());
    };
    return p;
  }

  PlantLoopSettings Settings(bool stop_at_ticks) const {
    PlantLoopSettings s;
    s.period_s = 1.0 / config.planner.rate_hz;
    s.duration_s = config.run.duration_s;
    s.stop_on_fall = config.run.stop_on_fall;
    s.stop_at_ticks = stop_at_ticks;
    return s;
  }
};

TEST(PlantLoopTest, TicksEveryPeriodAndEndsAtTheFirstTickAtItsDuration) {
  // 0.5 s at 100 Hz on a 2 ms plant: ticks 0..49 at k * 10 ms, five plant steps a period, 250
  // steps in all; the tick at 0.5 s scores the last period and ends the run.
  Recorder r({"run.duration_s=0.5", "run.stop_on_success=false"});
  RunPlantLoop(r.plant.state(), r.monitor, r.Settings(true), r.Parts(), nullptr, nullptr, nullptr);
  ASSERT_EQ(r.ticks.size(), 50u);
  for (std::size_t k = 0; k < r.ticks.size(); ++k) {
    EXPECT_EQ(r.ticks[k], static_cast<long>(k));
    EXPECT_NEAR(r.tick_times[k], 0.01 * k, 1e-9);
  }
  EXPECT_EQ(r.step_times.size(), 250u);
  EXPECT_NEAR(r.plant.time(), 0.5, 1e-9);
  // Each plant step was asked for first; the pass that found the end steps nothing.
  EXPECT_EQ(r.passes.size(), 251u);
  const RunSummary s = r.monitor.Finish();
  EXPECT_NEAR(s.sim_time_s, 0.5, 1e-9);  // the last period was scored
  EXPECT_FALSE(s.interrupted);
  EXPECT_FALSE(s.fell);
}

TEST(PlantLoopTest, LockStepHonoursAStopAtTheNextTickWallClockAtTheNextStep) {
  {  // at ticks only: the tick that asked finishes with its row and its period, then it stops
    Recorder r({"run.duration_s=1"});
    r.request_stop_at_tick = 10;
    RunPlantLoop(r.plant.state(), r.monitor, r.Settings(true), r.Parts(), nullptr, nullptr,
                 &r.stop);
    EXPECT_EQ(r.ticks.back(), 10);
    EXPECT_NEAR(r.plant.time(), 0.11, 1e-9);  // tick 10's period stepped, tick 11 not planned
    EXPECT_TRUE(r.monitor.summary().interrupted);
  }
  {  // before any step: nothing after the tick that asked
    Recorder r({"run.duration_s=1"});
    r.request_stop_at_tick = 10;
    RunPlantLoop(r.plant.state(), r.monitor, r.Settings(false), r.Parts(), nullptr, nullptr,
                 &r.stop);
    EXPECT_EQ(r.ticks.back(), 10);
    EXPECT_NEAR(r.plant.time(), 0.102, 1e-9);  // the step of the tick's own pass only
    EXPECT_TRUE(r.monitor.summary().interrupted);
  }
  {  // a part that ends the loop (a failed planner thread): no step after it, not interrupted
    Recorder r({"run.duration_s=1"});
    r.stop_at_pass = 7;
    RunPlantLoop(r.plant.state(), r.monitor, r.Settings(false), r.Parts(), nullptr, nullptr,
                 &r.stop);
    EXPECT_EQ(r.step_times.size(), 7u);
    EXPECT_FALSE(r.monitor.summary().interrupted);
  }
}

TEST(PlantLoopTest, TheGoalEndsABoundedLoopAtTheTickThatScoresIt) {
  // Success when every phase is done: the status reports them done from tick 20 on, so the
  // monitor's turn at tick 21 (the state after tick 20's period) finds the goal and the loop
  // ends there, before tick 21's turn and row. Unbounded (the viewer), it runs on.
  for (bool bounded : {true, false}) {
    Recorder r({"run.duration_s=1", "run.success=all_phases", "run.stop_on_success=true"});
    const int phases = static_cast<int>(r.config.task.goals.size());
    PlantLoopParts parts = r.Parts();
    const auto recorded = parts.tick;
    parts.tick = [&, recorded](long tick) {
      if (tick == 20) {
        r.completed = phases;
        r.phase = phases - 1;
      }
      return recorded(tick);
    };
    PlantLoopSettings settings = r.Settings(true);
    settings.bounded = bounded;
    RunLog* no_log = nullptr;
    RunPlantLoop(r.plant.state(), r.monitor, settings, parts, no_log, nullptr, nullptr);
    if (bounded) {
      EXPECT_EQ(r.ticks.back(), 20);
      EXPECT_NEAR(r.plant.time(), 0.21, 1e-9);
      EXPECT_TRUE(r.monitor.Done());
    } else {
      EXPECT_EQ(r.ticks.back(), 99);  // to its duration (the viewer's is infinite)
    }
    EXPECT_TRUE(r.monitor.Finish().success);
  }
}

TEST(PlantLoopTest, PassByPassOnAStateItDoesNotStepTicksOncePerNewestStateAndSkipsWhatItJumped) {
  // A controller's loop: the state is an estimate its parts set (here time moves 25 ms a pass, as
  // when a remote robot's states come 25 ms apart), and each pass is driven from outside. Ticks
  // are due every 10 ms of the state's time: each pass that reaches a due tick runs one tick and
  // one row on the newest state, and the ticks it jumped over are skipped, never caught up.
  Recorder r({"run.duration_s=1"});
  DataPtr estimate(mj_makeData(r.plant.model()));
  mj_forward(r.plant.model(), estimate.get());
  const RobotStateView view(r.plant.model(), estimate.get(), r.plant.robot());
  RunMonitor monitor(r.config.run, TaskScoring(r.config), 1, view);
  PlantLoopParts parts = r.Parts();
  std::vector<double> row_times;
  const double goal[3] = {0, 0, 0};
  parts.row = [&] {
    row_times.push_back(estimate->time);
    LogRow row;
    row.time = estimate->time;
    row.goal = goal;
    row.qpos = estimate->qpos;
    row.qvel = estimate->qvel;
    row.ctrl = estimate->ctrl;
    return row;
  };
  parts.tick = [&](long tick) {
    r.ticks.push_back(tick);
    return true;
  };
  long steps = 0;
  parts.step = [&] { ++steps; };  // the robot steps on its own
  PlantLoopSettings settings = r.Settings(false);
  settings.bounded = false;
  settings.duration_s = 0.1;
  RunLog log(::testing::TempDir() + "/plant_loop_passes.csv", r.plant.model());
  PlantLoop loop(view, monitor, settings, parts, &log, nullptr, nullptr);
  int passes = 0;
  for (; passes < 10; ++passes) {
    estimate->time = 0.025 * passes;
    if (!loop.Pass()) break;
  }
  // Passes at 0, 25, 50, 75, 100 ms run ticks 0, 1, 3, 6, 8 (due at 0, 10, 30, 60, 80 ms; 2, 4,
  // 5, 7, 9, 10 jumped over), one row each at the pass's own time. The pass at 125 ms finds tick
  // 11 due (110 ms), past the duration: the monitor scores that state, then the loop ends.
  EXPECT_EQ(r.ticks, (std::vector<long>{0, 1, 3, 6, 8}));
  ASSERT_EQ(row_times.size(), 5u);
  for (int k = 0; k < 5; ++k) EXPECT_EQ(row_times[k], 0.025 * k);
  EXPECT_EQ(passes, 5);
  EXPECT_EQ(steps, 5);
  EXPECT_EQ(monitor.summary().iterations, 5);
  EXPECT_FALSE(loop.Pass());  // ended, and it stays ended
}

}  // namespace
}  // namespace wbmppi
