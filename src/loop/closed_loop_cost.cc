#include "wbmppi/loop/closed_loop_cost.h"

#include <algorithm>
#include <cmath>

namespace wbmppi {

ClosedLoopCost::ClosedLoopCost(const mjModel* model, const Task& cost, const StateMap& from_plant,
                               double dt, int horizon, double t_start)
    : model_(model),
      cost_(cost),
      truth_(from_plant),
      data_(mj_makeData(model)),
      dt_(dt),
      horizon_(horizon),
      next_(t_start) {}

void ClosedLoopCost::AddIfDue(const mjData* d, double iteration_start) {
  if (!Due(d->time)) return;
  mjData* cd = data_.get();
  truth_.Set(d->qpos, d->qvel);
  mju_copy(cd->qpos, truth_.qpos(), model_->nq);
  mju_copy(cd->qvel, truth_.qvel(), model_->nv);
  mju_copy(cd->ctrl, d->ctrl, model_->nu);
  cd->time = d->time;
  mj_forward(model_, cd);
  const int k =
      std::clamp(static_cast<int>(std::lround((d->time - iteration_start) / dt_)), 0, horizon_);
  last_ = cost_.StageCost(model_, cd, k);
  total_ += last_;
  next_ += dt_;
}

void ClosedLoopCost::ChargeRemaining(double t_end) {
  for (double t = next_; t < t_end - 1e-9; t += dt_) total_ += last_;
}

}  // namespace wbmppi
