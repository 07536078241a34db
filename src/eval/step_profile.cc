#include "wbmppi/eval/step_profile.h"

#include <chrono>
#include <memory>
#include <nlohmann/json.hpp>
#include <utility>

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

// Each timed field with its MuJoCo timer and its JSON name.
struct TimedField {
  double StepProfile::*field;
  int timer;
  const char* name;
};
constexpr TimedField kTimed[] = {
    {&StepProfile::step_us, mjTIMER_STEP, "step_us"},
    {&StepProfile::position_us, mjTIMER_POSITION, "position_us"},
    {&StepProfile::kinematics_us, mjTIMER_POS_KINEMATICS, "kinematics_us"},
    {&StepProfile::inertia_us, mjTIMER_POS_INERTIA, "inertia_us"},
    {&StepProfile::collision_us, mjTIMER_POS_COLLISION, "collision_us"},
    {&StepProfile::make_us, mjTIMER_POS_MAKE, "make_us"},
    {&StepProfile::velocity_us, mjTIMER_VELOCITY, "velocity_us"},
    {&StepProfile::actuation_us, mjTIMER_ACTUATION, "actuation_us"},
    {&StepProfile::acceleration_us, mjTIMER_ACCELERATION, "acceleration_us"},
    {&StepProfile::constraint_us, mjTIMER_CONSTRAINT, "constraint_us"},
};
// The other per-step means, untimed or derived.
constexpr std::pair<double StepProfile::*, const char*> kOther[] = {
    {&StepProfile::integration_us, "integration_us"},
    {&StepProfile::contacts, "contacts"},
    {&StepProfile::rows, "rows"},
    {&StepProfile::solver_iterations, "solver_iterations"},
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
      for (const TimedField& t : kTimed) p.*t.field += d->timer[t.timer].duration;
      forward_us += d->timer[mjTIMER_FORWARD].duration;
    }
  p.integration_us = p.step_us - forward_us;
  const double n = static_cast<double>(p.steps);
  for (const TimedField& t : kTimed) p.*t.field /= n;
  for (const auto& [field, name] : kOther) p.*field /= n;
  return p;
}

std::string ToJson(const StepProfile& p) {
  nlohmann::ordered_json j;
  j["steps"] = p.steps;
  for (const TimedField& t : kTimed) j[t.name] = p.*t.field;
  for (const auto& [field, name] : kOther) j[name] = p.*field;
  return j.dump();
}

}  // namespace wbmppi
