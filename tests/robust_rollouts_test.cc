// planner.robust: randomised planner models drawn repeatably and different from each other,
// aggregation of per-model costs (worst of identical models is the mean and the single model,
// worst >= cvar >= mean on different ones, against the per-model costs); the rollout count; and
// the planner properties kept: same plan for any thread count, no allocation per iteration.
#include <gtest/gtest.h>

#include <algorithm>
#include <memory>
#include <vector>

#include "alloc_counter.h"
#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/run_config.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/sampling_planner.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

using testing::AllocationCounter;
using testing::Go1Fixture;

RobustConfig Ranges(int models) {
  RobustConfig r;
  r.models = models;
  r.payload_kg = {0.0, 3.0};
  r.kp_scale = {0.7, 1.3};
  r.floor_friction = {0.3, 1.0};
  return r;
}

TEST(RobustRolloutsTest, ModelsAreDrawnRepeatablyFromTheirRangesAndDiffer) {
  const RobustConfig r = Ranges(5);
  const std::vector<PerturbConfig> a = DrawPerturbations(r), b = DrawPerturbations(r);
  ASSERT_EQ(a.size(), 5u);
  EXPECT_FALSE(ChangesModel(a[0]));  // include_nominal
  for (int m = 1; m < 5; ++m) {
    EXPECT_EQ(a[m].kp_scale, b[m].kp_scale);
    EXPECT_EQ(a[m].payload_kg, b[m].payload_kg);
    EXPECT_GE(a[m].kp_scale, 0.7);
    EXPECT_LE(a[m].kp_scale, 1.3);
    EXPECT_GE(a[m].floor_friction, 0.3);
    EXPECT_LE(a[m].floor_friction, 1.0);
    EXPECT_EQ(a[m].mass_scale, 1.0);  // a degenerate range draws its value
    for (int k = 1; k < m; ++k) EXPECT_NE(a[m].kp_scale, a[k].kp_scale) << m << " " << k;
  }
  RobustConfig other = r;
  other.seed = r.seed + 1;
  EXPECT_NE(DrawPerturbations(other)[1].kp_scale, a[1].kp_scale);
  // And the models built from them differ where drawn.
  Go1Fixture f;
  const std::vector<ModelPtr> models = MakeRobustModels(f.model.get(), 1, r);
  EXPECT_EQ(mj_getTotalmass(models[0].get()), mj_getTotalmass(f.model.get()));
  EXPECT_NEAR(mj_getTotalmass(models[2].get()) - mj_getTotalmass(f.model.get()), a[2].payload_kg,
              1e-9);
  EXPECT_NE(models[1]->actuator_gainprm[0], models[2]->actuator_gainprm[0]);
}

// Per-sample costs after one iteration of `c` with the given rollout models.
std::vector<double> Costs(const MppiConfig& c, const std::vector<const mjModel*>& models,
                          std::vector<double>* per_model = nullptr) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, c.horizon);
  std::unique_ptr<Planner> p = MakePlanner(f.model.get(), c, task, models);
  p->ResetPlan(f.model->key_ctrl, 0.0);
  p->Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  const auto& s = dynamic_cast<const SamplingPlanner&>(*p);
  if (per_model)
    for (int n = 0; n < c.samples; ++n)
      for (int m = 0; m < static_cast<int>(models.size()); ++m)
        per_model->push_back(s.engine().model_cost(n, m));
  return s.sample_costs();
}

MppiConfig Small() {
  MppiConfig c;
  c.samples = 8;
  c.threads = 2;
  return c;
}

TEST(RobustRolloutsTest, WorstOfIdenticalModelsIsTheMeanAndTheSingleModel) {
  Go1Fixture f;
  const std::vector<const mjModel*> same(3, f.model.get());
  MppiConfig c = Small();
  const std::vector<double> single = Costs(c, {});
  c.robust.aggregate = RobustAggregate::kWorst;
  const std::vector<double> worst = Costs(c, same);
  c.robust.aggregate = RobustAggregate::kMean;
  const std::vector<double> mean = Costs(c, same);
  EXPECT_EQ(worst, single);  // the same rollout three times
  for (int n = 0; n < c.samples; ++n) EXPECT_NEAR(mean[n], worst[n], 1e-12 * worst[n]) << n;
}

TEST(RobustRolloutsTest, AggregatesOrderAndMatchThePerModelCosts) {
  Go1Fixture f;
  const std::vector<ModelPtr> owned = MakeRobustModels(f.model.get(), 1, Ranges(4));
  std::vector<const mjModel*> models;
  for (const ModelPtr& m : owned) models.push_back(m.get());
  MppiConfig c = Small();
  std::vector<double> per;
  c.robust.aggregate = RobustAggregate::kMean;
  const std::vector<double> mean = Costs(c, models, &per);
  c.robust.aggregate = RobustAggregate::kWorst;
  const std::vector<double> worst = Costs(c, models);
  c.robust.aggregate = RobustAggregate::kCvar;
  c.robust.cvar_alpha = 0.5;  // the worst 2 of 4
  const std::vector<double> cvar = Costs(c, models);
  c.robust.cvar_alpha = 1.0;
  const std::vector<double> cvar_all = Costs(c, models);
  for (int n = 0; n < c.samples; ++n) {
    std::vector<double> v(per.begin() + 4 * n, per.begin() + 4 * n + 4);
    EXPECT_NE(v[0], v[1]) << n;  // the models do differ
    std::sort(v.rbegin(), v.rend());
    EXPECT_DOUBLE_EQ(worst[n], v[0]);
    EXPECT_NEAR(mean[n], (v[0] + v[1] + v[2] + v[3]) / 4, 1e-9 * v[0]);
    EXPECT_NEAR(cvar[n], (v[0] + v[1]) / 2, 1e-9 * v[0]);
    EXPECT_NEAR(cvar_all[n], mean[n], 1e-9 * v[0]);
    EXPECT_GE(worst[n], cvar[n]);
    EXPECT_GE(cvar[n], mean[n]);
  }
}

TEST(RobustRolloutsTest, RolloutCountThreadIndependenceAndNoAllocation) {
  Go1Fixture f;
  const std::vector<ModelPtr> owned = MakeRobustModels(f.model.get(), 1, Ranges(3));
  std::vector<const mjModel*> models;
  for (const ModelPtr& m : owned) models.push_back(m.get());
  WalkTask task(f.model.get(), f.task_config, 40);
  for (RobustMode mode : {RobustMode::kEach, RobustMode::kSpread})
    for (PlannerAlgorithm a : {PlannerAlgorithm::kMppi, PlannerAlgorithm::kCem}) {
      std::vector<std::vector<double>> plans;
      for (int threads : {1, 2, 3}) {
        MppiConfig c = Small();
        c.algorithm = a;
        c.threads = threads;
        c.robust.mode = mode;
        std::unique_ptr<Planner> p = MakePlanner(f.model.get(), c, task, models);
        EXPECT_EQ(p->rollouts_per_iteration(), mode == RobustMode::kEach ? 24 : 8);
        p->ResetPlan(f.model->key_ctrl, 0.0);
        p->Iterate(f.qpos.data(), f.qvel.data(), 0.0);  // warm-up
        long allocations = 0;
        {
          AllocationCounter counter;
          for (int i = 1; i <= 3; ++i) p->Iterate(f.qpos.data(), f.qvel.data(), 0.01 * i);
          allocations = counter.count();
        }
        EXPECT_EQ(allocations, 0);
        const Plan& plan = p->plan();
        plans.emplace_back(plan.knot_values(), plan.knot_values() + plan.knots() * plan.nu());
      }
      EXPECT_EQ(plans[0], plans[1]);
      EXPECT_EQ(plans[0], plans[2]);
    }
}

TEST(RobustRolloutsTest, BadRobustFieldsAreRejectedWithTheFieldAndRange) {
  const std::string walk = std::string(WBMPPI_SOURCE_DIR) + "/configs/walk.yaml";
  auto message = [&](const std::string& set) {
    try {
      LoadRunConfig(walk, {set});
    } catch (const ConfigError& e) {
      return std::string(e.what());
    }
    return std::string("accepted");
  };
  EXPECT_NE(message("planner.robust.cvar_alpha=0").find("planner.robust.cvar_alpha"),
            std::string::npos);
  EXPECT_NE(message("planner.robust.kp_scale=[1.2, 0.8]").find("low <= high"), std::string::npos);
  EXPECT_NE(message("planner.robust.aggregate=median").find("mean, worst, cvar"), std::string::npos)
      << message("planner.robust.aggregate=median");
  EXPECT_NE(message("planner.robust.models=0").find("[1, 64]"), std::string::npos);
}

}  // namespace
}  // namespace wbmppi
