// planner.share_first_step: every rollout's first step starts from the same state, so the engine
// computes its position and velocity stages once per worker and model (mj_step1) and runs only
// mj_step2 per rollout. The result must be the plain mj_step rollout's, bit for bit: the same
// sample costs, divergence flags and plan, for every contact solver, with contacts that come and
// go inside the horizon, over several iterations (the primed data is renewed by each Begin), for
// rollouts that diverge in their first step, and in the randomised-model modes.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <string>
#include <vector>

#include "test_models.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/planner/mppi_planner.h"
#include "wbmppi/planner/planner.h"
#include "wbmppi/planner/sampling_planner.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi {
namespace {

using testing::Go1Fixture;

struct Outcome {
  std::vector<double> costs;  // every iteration's sample costs, in order
  std::vector<char> diverged;
  std::vector<double> plan;  // the last plan's knots
};

// Runs `iterations` iterations of `c` from (qpos, qvel), time advancing 0.01 s per iteration.
Outcome RunPlanner(const mjModel* m, MppiConfig c, Task& task, const double* qpos,
                   const double* qvel, const double* u0, bool share, int iterations,
                   const std::vector<const mjModel*>& models = {}, int path_stride = 0) {
  c.share_first_step = share;
  std::unique_ptr<Planner> p = MakePlanner(m, c, task, models);
  if (path_stride > 0) p->RecordRootPaths(path_stride);
  p->ResetPlan(u0, 0.0);
  Outcome out;
  for (int i = 0; i < iterations; ++i) {
    p->Iterate(qpos, qvel, 0.01 * i);
    const auto& s = dynamic_cast<const SamplingPlanner&>(*p);
    const std::vector<double>& costs = s.sample_costs();
    out.costs.insert(out.costs.end(), costs.begin(), costs.end());
    for (int n = 0; n < c.samples; ++n) out.diverged.push_back(s.sample_diverged()[n]);
  }
  const Plan& plan = p->plan();
  out.plan.assign(plan.knot_values(), plan.knot_values() + plan.knots() * plan.nu());
  return out;
}

void ExpectSame(const Outcome& a, const Outcome& b, const char* what) {
  ASSERT_EQ(a.costs.size(), b.costs.size()) << what;
  for (std::size_t i = 0; i < a.costs.size(); ++i)
    ASSERT_EQ(a.costs[i], b.costs[i]) << what << ": cost " << i;  // exactly, not nearly
  EXPECT_EQ(a.diverged, b.diverged) << what;
  EXPECT_EQ(a.plan, b.plan) << what;
}

MppiConfig Config(int threads) {
  MppiConfig c;
  c.samples = 12;
  c.threads = threads;
  return c;
}

TEST(RolloutEngineTest, SharedFirstStepIsBitIdenticalForEverySolverAndThreadCount) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  // A start state rolled 0.5 rad and lowered 5 cm: hips, thighs and the root reach the ground
  // in some rollouts and not in others, so the contact set changes within the horizon.
  std::vector<double> tilted = f.qpos;
  tilted[2] -= 0.05;
  tilted[3] = std::cos(0.25);
  tilted[4] = std::sin(0.25);
  for (int solver : {mjSOL_PGS, mjSOL_CG, mjSOL_NEWTON})
    for (const std::vector<double>* q : {&f.qpos, &tilted}) {
      ModelPtr m(mj_copyModel(nullptr, f.model.get()));
      m->opt.solver = solver;
      for (int threads : {1, 2}) {
        const Outcome plain = RunPlanner(m.get(), Config(threads), task, q->data(), f.qvel.data(),
                                         m->key_ctrl, false, 3);
        const Outcome shared = RunPlanner(m.get(), Config(threads), task, q->data(), f.qvel.data(),
                                          m->key_ctrl, true, 3);
        const std::string what = std::string(q == &f.qpos ? "standing" : "tilted") + ", solver " +
                                 std::to_string(solver) + ", " + std::to_string(threads) +
                                 " thread(s)";
        ExpectSame(plain, shared, what.c_str());
        int ok = 0;
        for (char d : shared.diverged) ok += !d;
        EXPECT_EQ(ok, static_cast<int>(shared.diverged.size()));  // all real rollouts
      }
    }
}

TEST(RolloutEngineTest, RecordingRootPathsChangesNoResult) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  for (int stride : {1, 3})
    for (bool share : {false, true}) {
      const Outcome plain = RunPlanner(f.model.get(), Config(2), task, f.qpos.data(), f.qvel.data(),
                                       f.model->key_ctrl, share, 3);
      const Outcome recorded = RunPlanner(f.model.get(), Config(2), task, f.qpos.data(),
                                          f.qvel.data(), f.model->key_ctrl, share, 3, {}, stride);
      ExpectSame(plain, recorded, ("stride " + std::to_string(stride)).c_str());
    }
}

TEST(RolloutEngineTest, RootPathsAreTheRolloutsRootPositions) {
  // Each recorded path is where the rollout took the root: replaying a sample's controls with
  // mj_step from the start state gives its points, and `best` is the lowest-cost sample.
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  MppiConfig c = Config(2);
  c.share_first_step = true;
  std::unique_ptr<Planner> p = MakePlanner(f.model.get(), c, task);
  const int stride = 4;
  p->RecordRootPaths(stride);
  EXPECT_EQ(p->root_paths().samples, c.samples);  // shaped before the first iteration
  p->ResetPlan(f.model->key_ctrl, 0.0);
  p->Iterate(f.qpos.data(), f.qvel.data(), 0.0);
  p->Iterate(f.qpos.data(), f.qvel.data(), 0.01);
  const auto& s = dynamic_cast<const SamplingPlanner&>(*p);
  const RootPaths r = p->root_paths();
  ASSERT_EQ(r.samples, c.samples);
  ASSERT_EQ(r.points, 1 + c.horizon / stride);
  EXPECT_EQ(r.stride, stride);
  EXPECT_EQ(r.dt, c.dt);
  int best = 0;
  for (int n = 1; n < c.samples; ++n)
    if (s.sample_costs()[n] < s.sample_costs()[best]) best = n;
  EXPECT_EQ(r.best, best);
  const mjModel* m = s.model();
  mjData* d = mj_makeData(m);
  for (int n : {0, best, c.samples - 1}) {
    const mjData* start = s.start_state();
    d->time = start->time;
    mju_copy(d->qpos, start->qpos, m->nq);
    mju_copy(d->qvel, start->qvel, m->nv);
    mju_copy(d->act, start->act, m->na);
    mju_copy(d->qacc_warmstart, start->qacc_warmstart, m->nv);
    for (int k = 0; k < 3; ++k) EXPECT_EQ(r.path(n)[k], f.qpos[k]) << "sample " << n;
    double moved = 0;
    for (int t = 0; t < c.horizon; ++t) {
      mju_copy(d->ctrl, s.sample_controls(n) + t * m->nu, m->nu);
      mj_step(m, d);
      if ((t + 1) % stride) continue;
      const double* x = r.path(n) + 3 * ((t + 1) / stride);
      for (int k = 0; k < 3; ++k) EXPECT_NEAR(x[k], d->qpos[k], 1e-9) << "sample " << n;
      moved = std::max(moved, std::abs(x[2] - f.qpos[2]));
    }
    EXPECT_GT(moved, 1e-4) << "sample " << n;  // the root moves within the horizon
  }
  mj_deleteData(d);
}

TEST(RolloutEngineTest, RootPathsNeedAFreeJoint) {
  ModelPtr m = testing::ExplodingModel();
  testing::SliderTask task(0.0);
  MppiConfig c = Config(1);
  c.horizon = 10;
  c.knots = 2;
  c.sigma = {0.5};
  std::unique_ptr<Planner> p = MakePlanner(m.get(), c, task);
  EXPECT_THROW(p->RecordRootPaths(2), ConfigError);
  EXPECT_EQ(p->root_paths().samples, 0);
}

TEST(RolloutEngineTest, SharedFirstStepIsBitIdenticalWhenRolloutsDivergeInTheirFirstStep) {
  ModelPtr m = testing::ExplodingModel();
  testing::SliderTask task(0.0);
  MppiConfig c = Config(2);
  c.horizon = 10;
  c.knots = 2;
  c.sigma = {0.5};
  const double q = 0, v = 0, u0 = 0;
  const Outcome plain = RunPlanner(m.get(), c, task, &q, &v, &u0, false, 3);
  const Outcome shared = RunPlanner(m.get(), c, task, &q, &v, &u0, true, 3);
  ExpectSame(plain, shared, "exploding");
  int diverged = 0;
  for (char d : shared.diverged) diverged += d;
  EXPECT_GT(diverged, static_cast<int>(shared.diverged.size()) / 2);  // MuJoCo reset the data
}

TEST(RolloutEngineTest, SharedFirstStepIsBitIdenticalWithRandomisedModels) {
  Go1Fixture f;
  WalkTask task(f.model.get(), f.task_config, 40);
  RobustConfig r;
  r.models = 3;
  r.payload_kg = {0.0, 3.0};
  r.kp_scale = {0.7, 1.3};
  r.floor_friction = {0.3, 1.0};
  const std::vector<ModelPtr> owned = MakeRobustModels(f.model.get(), 1, r);
  std::vector<const mjModel*> models;
  for (const ModelPtr& m : owned) models.push_back(m.get());
  for (RobustMode mode : {RobustMode::kEach, RobustMode::kSpread}) {
    MppiConfig c = Config(2);
    c.robust.mode = mode;
    const Outcome plain = RunPlanner(f.model.get(), c, task, f.qpos.data(), f.qvel.data(),
                                     f.model->key_ctrl, false, 2, models);
    const Outcome shared = RunPlanner(f.model.get(), c, task, f.qpos.data(), f.qvel.data(),
                                      f.model->key_ctrl, true, 2, models);
    ExpectSame(plain, shared, mode == RobustMode::kEach ? "each" : "spread");
  }
}

}  // namespace
}  // namespace wbmppi
