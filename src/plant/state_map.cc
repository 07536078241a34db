#include "wbmppi/plant/state_map.h"

#include <cmath>
#include <string>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

int QposSize(int type) { return type == mjJNT_FREE ? 7 : type == mjJNT_BALL ? 4 : 1; }
int DofSize(int type) { return type == mjJNT_FREE ? 6 : type == mjJNT_BALL ? 3 : 1; }

std::string JointName(const mjModel* m, int j) {
  const char* n = mj_id2name(m, mjOBJ_JOINT, j);
  return n && *n ? "'" + std::string(n) + "'" : "#" + std::to_string(j);
}

// The source model's free joint of the body named like target body b, or -1.
int FreeJointOfSameBody(const mjModel* from, const mjModel* to, int b) {
  const char* name = mj_id2name(to, mjOBJ_BODY, b);
  if (!name || !*name) return -1;
  const int sb = mj_name2id(from, mjOBJ_BODY, name);
  if (sb < 0 || from->body_jntnum[sb] != 1) return -1;
  const int j = from->body_jntadr[sb];
  return from->jnt_type[j] == mjJNT_FREE ? j : -1;
}

// Why joint j of `to` cannot be a planar joint of a free body ("" if it can).
std::string PlanarProblem(const mjModel* to, int j) {
  const int b = to->jnt_bodyid[j];
  const double* q = to->body_quat + 4 * b;
  if (to->body_parentid[b] != 0) return "its body is not a child of the world";
  if (std::abs(q[0] - 1) > 1e-12 || std::abs(q[1]) + std::abs(q[2]) + std::abs(q[3]) > 1e-12)
    return "its body is rotated against the world";
  const double* a = to->jnt_axis + 3 * j;
  if (to->jnt_type[j] == mjJNT_SLIDE) {
    for (int k = to->body_jntadr[b]; k < j; ++k)
      if (to->jnt_type[k] != mjJNT_SLIDE) return "a slide follows a hinge";
    for (int k = to->body_jntadr[b]; k < j; ++k)
      if (std::abs(mju_dot3(a, to->jnt_axis + 3 * k)) > 1e-9) return "slide axes not orthogonal";
    return "";
  }
  if (to->jnt_type[j] == mjJNT_HINGE) {
    if (j != to->body_jntadr[b] + to->body_jntnum[b] - 1) return "a hinge that is not last";
    if (std::abs(a[0]) + std::abs(a[1]) > 1e-9) return "a hinge axis that is not vertical";
    const double* p = to->jnt_pos + 3 * j;
    if (std::abs(p[0]) + std::abs(p[1]) > 1e-12) return "a hinge off the body's origin";
    return "";
  }
  return "a ball or free joint";
}

}  // namespace

StateMap::StateMap(const mjModel* model) : nq_(model->nq), nv_(model->nv) {}

StateMap::StateMap(const mjModel* from, const mjModel* to) : nq_(to->nq), nv_(to->nv) {
  if (from->nu != to->nu)
    throw ConfigError("planner and plant models differ in actuators (nu " + std::to_string(to->nu) +
                      "/" + std::to_string(from->nu) + ")");
  identity_ = from->nq == to->nq && from->nv == to->nv && from->njnt == to->njnt;
  for (int j = 0; j < to->njnt; ++j) {
    const int type = to->jnt_type[j];
    const char* name = mj_id2name(to, mjOBJ_JOINT, j);
    const int s = name && *name ? mj_name2id(from, mjOBJ_JOINT, name) : (identity_ ? j : -1);
    if (s >= 0 && from->jnt_type[s] == type) {
      copies_.push_back({from->jnt_qposadr[s], to->jnt_qposadr[j], QposSize(type),
                         from->jnt_dofadr[s], to->jnt_dofadr[j], DofSize(type)});
      identity_ = identity_ && s == j;
      continue;
    }
    identity_ = false;
    const int free = FreeJointOfSameBody(from, to, to->jnt_bodyid[j]);
    const std::string problem = free < 0 ? "" : PlanarProblem(to, j);
    if (free < 0 || !problem.empty())
      throw ConfigError(
          "planner model joint " + JointName(to, j) +
          " has no joint of that name and type in the plant model" +
          (free < 0 ? std::string(", and its body is not a free body there")
                    : ", and it cannot be a planar joint of the plant's free body: " + problem) +
          " (a planar body has slides along world axes, then at most one vertical hinge)");
    Planar p;
    p.qpos_from = from->jnt_qposadr[free];
    p.dof_from = from->jnt_dofadr[free];
    p.qpos_to = to->jnt_qposadr[j];
    p.dof_to = to->jnt_dofadr[j];
    p.hinge = type == mjJNT_HINGE;
    mju_copy3(p.axis, to->jnt_axis + 3 * j);
    mju_normalize3(p.axis);
    mju_copy3(p.origin, to->body_pos + 3 * to->jnt_bodyid[j]);
    p.reference = to->qpos0[p.qpos_to];
    planar_.push_back(p);
  }
}

void StateMap::Map(const double* qpos, const double* qvel, double* to_qpos, double* to_qvel) const {
  for (const Copy& c : copies_) {
    mju_copy(to_qpos + c.qpos_to, qpos + c.qpos_from, c.nq);
    mju_copy(to_qvel + c.dof_to, qvel + c.dof_from, c.nv);
  }
  for (const Planar& p : planar_) {
    const double* pos = qpos + p.qpos_from;  // position, then orientation quaternion (w, x, y, z)
    const double* quat = pos + 3;
    const double* v = qvel + p.dof_from;  // linear velocity (world), angular velocity (body)
    if (!p.hinge) {
      const double d[3] = {pos[0] - p.origin[0], pos[1] - p.origin[1], pos[2] - p.origin[2]};
      to_qpos[p.qpos_to] = p.reference + mju_dot3(p.axis, d);
      to_qvel[p.dof_to] = mju_dot3(p.axis, v);
      continue;
    }
    const double w = quat[0], x = quat[1], y = quat[2], z = quat[3];
    const double yaw = std::atan2(2 * (w * z + x * y), 1 - 2 * (y * y + z * z));
    double omega[3];
    mju_rotVecQuat(omega, v + 3, quat);  // to the world
    to_qpos[p.qpos_to] = p.reference + p.axis[2] * yaw;
    to_qvel[p.dof_to] = p.axis[2] * omega[2];
  }
}

}  // namespace wbmppi
