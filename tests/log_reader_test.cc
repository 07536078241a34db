// Reading a run's log back (LogParser, ReadLog) and planning from its states
// (MeasurePlannerOnStates, `wbmppi bench --states`).
#include "wbmppi/eval/log_reader.h"

#include <gtest/gtest.h>
#include <unistd.h>

#include <cmath>
#include <filesystem>
#include <fstream>
#include <string>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/eval/planner_benchmark.h"
#include "wbmppi/eval/run_log.h"
#include "wbmppi/loop/planning_stack.h"
#include "wbmppi/loop/sync_runner.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {
namespace {

namespace fs = std::filesystem;
const std::string kConfigs = std::string(WBMPPI_SOURCE_DIR) + "/configs/";

fs::path TempPath(const std::string& name) {
  return fs::temp_directory_path() /
         ("wbmppi_log_reader_" + std::to_string(::getpid()) + "_" + name);
}

ModelPtr PlantModel(const RunConfig& c) {
  return LoadScene(c.model.plant, "plant", c.scene, KeyframeXml(c.model.keyframes));
}

TEST(LogReaderTest, ReadsBackEveryStateAndControlRunLogWrote) {
  const RunConfig config = LoadRunConfig(kConfigs + "box_push_forward.yaml", {});
  const ModelPtr m = PlantModel(config);
  const fs::path path = TempPath("roundtrip.csv");
  // Rows with values over many magnitudes and signs: RunLog writes 6 significant digits.
  auto value = [](int row, int i) { return std::pow(-1.7, i % 9) * (1 + row) / (3.0 + i); };
  const int rows = 4;
  {
    RunLog log(path.string(), m.get());
    std::vector<double> q(m->nq), v(m->nv), u(m->nu);
    const double goal[3] = {1, 2, 3};
    for (int r = 0; r < rows; ++r) {
      for (int i = 0; i < m->nq; ++i) q[i] = value(r, i);
      for (int i = 0; i < m->nv; ++i) v[i] = value(r, 100 + i);
      for (int i = 0; i < m->nu; ++i) u[i] = value(r, 200 + i);
      LogRow row;
      row.time = 0.01 * r;
      row.phase = r / 2;
      row.goal = goal;
      row.qpos = q.data();
      row.qvel = v.data();
      row.ctrl = u.data();
      log.Write(row);
    }
  }
  const std::vector<LoggedState> read = ReadLog(path.string(), m.get());
  ASSERT_EQ(read.size(), static_cast<std::size_t>(rows));
  auto near6 = [](double a, double b) { return std::abs(a - b) <= 5e-6 * std::abs(b); };
  for (int r = 0; r < rows; ++r) {
    const LoggedState& s = read[r];
    EXPECT_NEAR(s.time, 0.01 * r, 1e-12);
    EXPECT_EQ(s.phase, r / 2);
    EXPECT_EQ(s.goal[2], 3.0);
    ASSERT_EQ(static_cast<int>(s.qpos.size()), m->nq);
    ASSERT_EQ(static_cast<int>(s.qvel.size()), m->nv);
    ASSERT_EQ(static_cast<int>(s.ctrl.size()), m->nu);
    for (int i = 0; i < m->nq; ++i) EXPECT_TRUE(near6(s.qpos[i], value(r, i))) << r << " " << i;
    for (int i = 0; i < m->nv; ++i)
      EXPECT_TRUE(near6(s.qvel[i], value(r, 100 + i))) << r << " " << i;
    for (int i = 0; i < m->nu; ++i)
      EXPECT_TRUE(near6(s.ctrl[i], value(r, 200 + i))) << r << " " << i;
  }

  // Read with the walk's plant (no box): the first column that differs is named.
  const ModelPtr walk = PlantModel(LoadRunConfig(kConfigs + "walk.yaml", {}));
  try {
    ReadLog(path.string(), walk.get());
    ADD_FAILURE() << "a push log read as a walk log";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("column 25 is 'box_x', the model's is 'root_vx'"),
              std::string::npos)
        << e.what();
  }
  // A malformed row is named by its line.
  {
    std::ofstream append(path, std::ios::app);
    append << "0.05,0,nonsense\n";
  }
  try {
    ReadLog(path.string(), m.get());
    ADD_FAILURE() << "a malformed row was read";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("line 6"), std::string::npos) << e.what();
  }
  fs::remove(path);
}

TEST(LogReaderTest, BenchOnLoggedStatesPlansOnceFromEachAndFollowsTheRunsPhases) {
  // A 1.3 s walk: 1 s standing (the first phase's dwell), then trotting. Planning from its logged
  // states with the whole task program walks the task through the same phases.
  const RunConfig config =
      LoadRunConfig(kConfigs + "walk.yaml", {"run.duration_s=1.3", "planner.samples=8"});
  const fs::path path = TempPath("walk.csv");
  {
    SyncRunner runner(config);
    RunLog log(path.string(), runner.plant_model());
    runner.Run(&log);
  }
  const ModelPtr plant = PlantModel(config);
  const std::vector<LoggedState> rows = ReadLog(path.string(), plant.get());
  ASSERT_EQ(rows.size(), 130u);
  ASSERT_EQ(rows.front().phase, 0);
  ASSERT_EQ(rows.back().phase, 1);  // the run did change phase
  const ModelPtr model = LoadPlannerModel(config);
  std::vector<PlanningStart> starts;
  for (const LoggedState& r : rows) starts.push_back({r.time, r.qpos, r.qvel});
  const std::unique_ptr<TaskProgram> task =
      MakeTaskProgram(model.get(), config, config.planner.horizon);
  const BenchmarkResult b =
      MeasurePlannerOnStates(model.get(), *task, config.planner, starts, rows.front().ctrl.data());
  EXPECT_EQ(b.iterations, 130);
  EXPECT_EQ(task->goals().index(), rows.back().phase);
  EXPECT_GT(b.rate_hz, 0);
  EXPECT_GT(b.raw_steps_per_s, 0);
  fs::remove(path);
}

}  // namespace
}  // namespace wbmppi
