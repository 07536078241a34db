// The step profile of `wbmppi bench --stages` (ProfileSteps): its counts against a plain mj_step
// loop, its stages nested as MuJoCo times them, and its input checks.
#include "wbmppi/eval/step_profile.h"

#include <gtest/gtest.h>

#include <vector>

#include "test_models.h"
#include "wbmppi/config/config_error.h"

namespace wbmppi {
namespace {

constexpr int kHorizon = 20;

struct Starts {
  std::vector<PlanningStart> states;
  std::vector<std::vector<double>> ctrls;
};

// The fixture's state, and the same with the base 1 cm higher (fewer feet touching at first).
Starts Go1Starts(const testing::Go1Fixture& f) {
  Starts s;
  for (double lift : {0.0, 0.01}) {
    PlanningStart p{0.0, f.qpos, f.qvel};
    p.qpos[2] += lift;
    s.states.push_back(p);
    s.ctrls.emplace_back(f.qpos.begin() + 7, f.qpos.end());  // the servos hold the joint angles
  }
  return s;
}

TEST(StepProfileTest, CountsAreThoseOfThePlainStepLoop) {
  const testing::Go1Fixture f;
  const mjModel* m = f.model.get();
  ASSERT_EQ(static_cast<int>(f.qpos.size()) - 7, m->nu);
  const Starts s = Go1Starts(f);
  const StepProfile p = ProfileSteps(m, s.states, s.ctrls, kHorizon, 3);
  EXPECT_EQ(p.steps, 3L * 2 * kHorizon);

  // The same rollouts without timers: the counts are deterministic, so they match exactly.
  mjData* d = mj_makeData(m);
  double contacts = 0, rows = 0, iterations = 0;
  for (std::size_t i = 0; i < s.states.size(); ++i) {
    mj_resetData(m, d);
    mju_copy(d->qpos, s.states[i].qpos.data(), m->nq);
    mju_copy(d->qvel, s.states[i].qvel.data(), m->nv);
    mju_copy(d->ctrl, s.ctrls[i].data(), m->nu);
    for (int k = 0; k < kHorizon; ++k) {
      mj_step(m, d);
      contacts += d->ncon, rows += d->nefc, iterations += d->solver_iter;
    }
  }
  mj_deleteData(d);
  const double n = 2.0 * kHorizon;
  EXPECT_DOUBLE_EQ(p.contacts, contacts / n);
  EXPECT_DOUBLE_EQ(p.rows, rows / n);
  EXPECT_DOUBLE_EQ(p.solver_iterations, iterations / n);
  // A standing quadruped: its four feet touch, each contact at least one constraint row.
  EXPECT_GE(p.contacts, 3.5);
  EXPECT_GE(p.rows, p.contacts);
}

TEST(StepProfileTest, StagesNestAsMuJoCoTimesThem) {
  const testing::Go1Fixture f;
  const Starts s = Go1Starts(f);
  const StepProfile p = ProfileSteps(f.model.get(), s.states, s.ctrls, kHorizon, 2);
  EXPECT_GT(p.step_us, 0);
  EXPECT_GT(p.constraint_us, 0);  // contacts to solve
  EXPECT_GT(p.collision_us, 0);
  // Each inner stage runs inside its outer one on a monotonic clock, so the parts never exceed
  // the whole.
  EXPECT_LE(p.kinematics_us + p.inertia_us + p.collision_us + p.make_us, p.position_us);
  EXPECT_LE(p.position_us + p.velocity_us + p.actuation_us + p.acceleration_us + p.constraint_us,
            p.step_us - p.integration_us);
  EXPECT_GT(p.integration_us, 0);
}

TEST(StepProfileTest, AModelWithoutContactsHasNoRowsAndTheTimerCallbackIsRestored) {
  const ModelPtr m = testing::SliderModel();
  const mjfTime before = mjcb_time;
  const StepProfile p = ProfileSteps(m.get(), {{0.0, {0.0}, {0.0}}}, {{0.5}}, kHorizon, 4);
  EXPECT_EQ(mjcb_time, before);
  EXPECT_EQ(p.steps, 4L * kHorizon);
  EXPECT_EQ(p.contacts, 0);
  EXPECT_EQ(p.rows, 0);
  EXPECT_GT(p.step_us, 0);
}

TEST(StepProfileTest, BadInputIsRefusedWithTheSizes) {
  const ModelPtr m = testing::SliderModel();
  EXPECT_THROW(ProfileSteps(m.get(), {}, {}, kHorizon, 1), ConfigError);
  EXPECT_THROW(ProfileSteps(m.get(), {{0.0, {0.0}, {0.0}}}, {{0.5}}, 0, 1), ConfigError);
  EXPECT_THROW(ProfileSteps(m.get(), {{0.0, {0.0}, {0.0}}}, {{0.5}}, kHorizon, 0), ConfigError);
  EXPECT_THROW(ProfileSteps(m.get(), {{0.0, {0.0, 1.0}, {0.0}}}, {{0.5}}, kHorizon, 1),
               ConfigError);
  EXPECT_THROW(ProfileSteps(m.get(), {{0.0, {0.0}, {0.0}}}, {{0.5, 0.1}}, kHorizon, 1),
               ConfigError);
  try {
    ProfileSteps(m.get(), {{0.0, {0.0}, {0.0}}}, {}, kHorizon, 1);
    FAIL() << "no throw";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("0 controls for 1 starts"), std::string::npos) << e.what();
  }
}

}  // namespace
}  // namespace wbmppi
