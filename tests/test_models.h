#pragma once
// Small models and tasks with known answers for planner tests.

#include <string>
#include <vector>

#include "wbmppi/plant/mujoco_model.h"
#include "wbmppi/task/task.h"
#include "wbmppi/task/walk_task.h"

namespace wbmppi::testing {

/// Compiles MJCF text (`name` in error messages and the temporary file's name).
ModelPtr FromString(const std::string& xml, const std::string& name);

/// A 1-DoF slider (mass 1 kg) driven by a position servo (kp 20, ctrl in [-1, 1]).
ModelPtr SliderModel();

/// A slider whose motor has a gear of 1e12: any control far from 0 makes qacc blow up.
ModelPtr ExplodingModel();

/// The Go1 flat planner model from models/go1.
ModelPtr Go1PlannerModel();

/// The Go1 planner model at its keyframe with a little forward motion (0.1 m/s, so contacts and
/// velocities matter), and a walk task config trotting at 0.4 m/s to (1, 0).
struct Go1Fixture {
  ModelPtr model = Go1PlannerModel();
  WalkTaskConfig task_config;
  std::vector<double> qpos, qvel;
  Go1Fixture();
};

/// SliderTask's cost of holding the slider's servo target at u for `steps` steps from rest at 0
/// (the oracle the planners' cost is compared with).
double SliderConstantCost(const mjModel* m, double u, double target, int steps);

/// Cost (x - target)^2 per step for the slider's position.
class SliderTask : public Task {
 public:
  explicit SliderTask(double target) : target_(target) {}
  void BeginIteration(const mjModel*, const mjData*, double, int, double) override {}
  double StageCost(const mjModel*, const mjData* d, int) const override {
    const double e = d->qpos[0] - target_;
    return e * e;
  }

 private:
  double target_;
};

}  // namespace wbmppi::testing
