#include "wbmppi/estimation/robot_layout.h"

#include "wbmppi/config/config_error.h"

namespace wbmppi {

RobotLayout RobotLayout::Find(const mjModel* m, const std::string& who) {
  RobotLayout r;
  const int trunk = mj_name2id(m, mjOBJ_BODY, "trunk");
  if (trunk < 0 || m->body_jntadr[trunk] < 0 || m->jnt_type[m->body_jntadr[trunk]] != mjJNT_FREE)
    throw ConfigError(who + ": model has no free body 'trunk'");
  r.root_qpos = m->jnt_qposadr[m->body_jntadr[trunk]];
  r.root_dof = m->jnt_dofadr[m->body_jntadr[trunk]];
  const int box = mj_name2id(m, mjOBJ_BODY, "box");
  if (box >= 0 && m->body_jntadr[box] >= 0 && m->jnt_type[m->body_jntadr[box]] == mjJNT_FREE) {
    r.box_qpos = m->jnt_qposadr[m->body_jntadr[box]];
    r.box_dof = m->jnt_dofadr[m->body_jntadr[box]];
  }
  if (m->nu != 12) throw ConfigError(who + ": 12 joint actuators expected");
  for (int i = 0; i < 12; ++i) {
    const int j = m->actuator_trnid[2 * i];
    r.joint_qpos[i] = m->jnt_qposadr[j];
    r.joint_dof[i] = m->jnt_dofadr[j];
  }
  static const char* kFeet[4] = {"FR_foot", "FL_foot", "RR_foot", "RL_foot"};
  for (int f = 0; f < 4; ++f) {
    r.foot_geom[f] = mj_name2id(m, mjOBJ_GEOM, kFeet[f]);
    if (r.foot_geom[f] < 0) throw ConfigError(who + ": model has no geom " + kFeet[f]);
  }
  return r;
}

}  // namespace wbmppi
