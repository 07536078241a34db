#include "wbmppi/eval/step_profile.h"

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

mjtNum NowUs() {
  return std::chrono::duration<double, std::micro>(
             std::chrono::steady_clock::now().time_since_epoch())
      .count();
}

// Restores the global timer callback on every exit.
struct TimerCallback {
  mjfTime saved = mjcb_time;
  TimerCallback() { mjcb_time = NowUs; }
  ~TimerCallback() { mjcb_time = saved; }
};

struct DataDeleter {
  void operator()(mjData* d) const { mj_deleteData(d); }
};

}  // namespace

StepProfile ProfileSteps(const mjModel* model, const std::vector<PlanningStart>& starts,
                         const std::vector<std::vector<double>>& ctrls, int horizon, int repeats) {
  if (starts.empty()) throw ConfigError("step profile: no start states");
  if (horizon < 1 || repeats < 1)
    throw ConfigError("step profile: horizon " + std::to_string(horizon) + " and repeats " +
                      std::to_string(repeats) + " must both be at least 1");
  if (ctrls.size() != starts.size())
    throw ConfigError("step profile: " + std::to_string(ctrls.size()) + " controls for " +
                      std::to_string(starts.size()) + " starts");
  for (std::size_t i = 0; i < starts.size(); ++i)
    if (static_cast<int>(starts[i].qpos.size()) != model->nq ||
        static_cast<int>(starts[i].qvel.size()) != model->nv ||
        static_cast<int>(ctrls[i].size()) != model->nu)
      throw ConfigError("step profile: start " + std::to_string(i) +
                        " does not match the model's nq, nv, nu (" + std::to_string(model->nq) +
                        ", " + std::to_string(model->nv) + ", " + std::to_string(model->nu) + ")");
  std::unique_ptr<mjData, DataDeleter> owned(mj_makeData(model));
  mjData* d = owned.get();
  StepProfile p;
  const TimerCallback timers;
  double forward_us = 0;
  for (int r = 0; r < repeats; ++r)
    for (std::size_t i = 0; i < starts.size(); ++i) {
      mj_resetData(model, d);  // also zeroes the timers
      d->time = starts[i].time;
      mju_copy(d->qpos, starts[i].qpos.data(), model->nq);
      mju_copy(d->qvel, starts[i].qvel.data(), model->nv);
      mju_copy(d->ctrl, ctrls[i].data(), model->nu);
      for (int k = 0; k < horizon; ++k) {
        mj_step(model, d);
        p.contacts += d->ncon;
        p.rows += d->nefc;
        p.solver_iterations += d->solver_iter;
      }
      p.steps += horizon;
      p.step_us += d->timer[mjTIMER_STEP].duration;
      forward_us += d->timer[mjTIMER_FORWARD].duration;
      p.position_us += d->timer[mjTIMER_POSITION].duration;
      p.kinematics_us += d->timer[mjTIMER_POS_KINEMATICS].duration;
      p.inertia_us += d->timer[mjTIMER_POS_INERTIA].duration;
      p.collision_us += d->timer[mjTIMER_POS_COLLISION].duration;
      p.make_us += d->timer[mjTIMER_POS_MAKE].duration;
      p.velocity_us += d->timer[mjTIMER_VELOCITY].duration;
      p.actuation_us += d->timer[mjTIMER_ACTUATION].duration;
      p.acceleration_us += d->timer[mjTIMER_ACCELERATION].duration;
      p.constraint_us += d->timer[mjTIMER_CONSTRAINT].duration;
    }
  p.integration_us = p.step_us - forward_us;
  const double n = static_cast<double>(p.steps);
  for (double* x :
       {&p.step_us, &p.position_us, &p.kinematics_us, &p.inertia_us, &p.collision_us, &p.make_us,
        &p.velocity_us, &p.actuation_us, &p.acceleration_us, &p.constraint_us, &p.integration_us,
        &p.contacts, &p.rows, &p.solver_iterations})
    *x /= n;
  return p;
}

std::string ToJson(const StepProfile& p) {
  nlohmann::ordered_json j;
  j["steps"] = p.steps;
  j["step_us"] = p.step_us;
  j["position_us"] = p.position_us;
  j["kinematics_us"] = p.kinematics_us;
  j["inertia_us"] = p.inertia_us;
  j["collision_us"] = p.collision_us;
  j["make_us"] = p.make_us;
  j["velocity_us"] = p.velocity_us;
  j["actuation_us"] = p.actuation_us;
  j["acceleration_us"] = p.acceleration_us;
  j["constraint_us"] = p.constraint_us;
  j["integration_us"] = p.integration_us;
  j["contacts"] = p.contacts;
  j["rows"] = p.rows;
  j["solver_iterations"] = p.solver_iterations;
  return j.dump();
}

}  // namespace wbmppi
