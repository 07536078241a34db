#include "wbmppi/loop/state_predictor.h"

#include <cmath>

namespace wbmppi {

StatePredictor::StatePredictor(const mjModel* model, double max_step)
    : model_(mj_copyModel(nullptr, model)), data_(mj_makeData(model_.get())), max_step_(max_step) {}

void StatePredictor::Predict(const double* qpos, const double* qvel, double time, const Plan& plan,
                             double ahead) {
  mjModel* m = model_.get();
  mjData* d = data_.get();
  mju_copy(d->qpos, qpos, m->nq);
  mju_copy(d->qvel, qvel, m->nv);
  mju_zero(d->act, m->na);
  mju_zero(d->qacc_warmstart, m->nv);
  d->time = time;
  if (!(ahead > 0)) return;
  const int steps = static_cast<int>(std::ceil(ahead / max_step_ - 1e-9));
  m->opt.timestep = ahead / steps;
  for (int k = 0; k < steps; ++k) {
    plan.Evaluate(d->time, d->ctrl);
    mj_step(m, d);
  }
  d->time = time + ahead;  // exactly, whatever the steps' rounding
}

}  // namespace wbmppi
