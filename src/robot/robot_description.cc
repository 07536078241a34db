#include "wbmppi/robot/robot_description.h"

#include <algorithm>
#include <cmath>

#include "wbmppi/config/config_error.h"
#include "wbmppi/robot/model_names.h"

namespace wbmppi {

namespace {

bool HasFreeJoint(const mjModel* m, int body) {
  const int j = m->body_jntadr[body];
  return j >= 0 && m->jnt_type[j] == mjJNT_FREE;
}

bool Below(const mjModel* m, int body, int root);

// True if any actuator drives a joint of `root`'s subtree.
bool HoldsActuators(const mjModel* m, int root) {
  for (int i = 0; i < m->nu; ++i)
    if (m->actuator_trntype[i] == mjTRN_JOINT &&
        Below(m, m->jnt_bodyid[m->actuator_trnid[2 * i]], root))
      return true;
  return false;
}

// True if `body` and every body above it have no joints: it is welded to the world.
bool Welded(const mjModel* m, int body) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (m->body_jntnum[b] > 0) return false;
  return body > 0;
}

int FindRoot(const mjModel* m, const RobotConfig& c, const std::string& who) {
  if (c.root_body.empty()) {
    // The first free body that carries actuated joints (a free object has none) ...
    for (int j = 0; j < m->njnt; ++j)
      if (m->jnt_type[j] == mjJNT_FREE && HoldsActuators(m, m->jnt_bodyid[j]))
        return m->jnt_bodyid[j];
    // ... else a fixed base: the world's child whose subtree holds the first actuator's joint.
    if (m->nu > 0 && m->actuator_trntype[0] == mjTRN_JOINT) {
      int b = m->jnt_bodyid[m->actuator_trnid[0]];
      while (b > 0 && m->body_parentid[b] != 0) b = m->body_parentid[b];
      if (b > 0 && Welded(m, b)) return b;
    }
    throw ConfigError(who +
                      ": field 'robot.root_body': the model has neither a free body with actuated "
                      "joints nor a body welded to the world that carries them");
  }
  const int b = mj_name2id(m, mjOBJ_BODY, c.root_body.c_str());
  if (b < 0 || !(HasFreeJoint(m, b) || Welded(m, b)))
    throw ConfigError(
        who + ": field 'robot.root_body': no free or world-welded body '" + c.root_body +
        "' in the model (free bodies: " + ModelNames(m, mjOBJ_BODY, m->nbody, HasFreeJoint) +
        "; welded: " + ModelNames(m, mjOBJ_BODY, m->nbody, Welded) + ")");
  return b;
}

bool Below(const mjModel* m, int body, int root) {
  for (int b = body; b > 0; b = m->body_parentid[b])
    if (b == root) return true;
  return false;
}

// Leaf bodies below the root, in tree order; in each the geom farthest from the body's origin.
std::vector<int> DefaultFeet(const mjModel* m, int root) {
  std::vector<int> feet;
  for (int b = root + 1; b < m->nbody; ++b) {
    if (!Below(m, b, root)) continue;
    bool leaf = true;
    for (int c = b + 1; c < m->nbody && leaf; ++c) leaf = m->body_parentid[c] != b;
    if (!leaf || m->body_geomnum[b] == 0) continue;
    int best = -1;
    double far = -1;
    for (int g = m->body_geomadr[b]; g < m->body_geomadr[b] + m->body_geomnum[b]; ++g) {
      const double* p = m->geom_pos + 3 * g;
      const double d = std::sqrt(p[0] * p[0] + p[1] * p[1] + p[2] * p[2]);
      if (d > far) far = d, best = g;
    }
    feet.push_back(best);
  }
  return feet;
}

}  // namespace

bool ActuatorIsServo(const mjModel* m, int i) {
  return m->actuator_biastype[i] == mjBIAS_AFFINE && m->actuator_biasprm[i * mjNBIAS + 1] != 0;
}

void ActuatorServoGains(const mjModel* m, int i, double* kp, double* kd) {
  const double gear = m->actuator_gear[6 * i];
  *kp = m->actuator_gainprm[i * mjNGAIN] * gear;
  *kd = m->dof_damping[m->jnt_dofadr[m->actuator_trnid[2 * i]]] -
        m->actuator_biasprm[i * mjNBIAS + 2] * gear * gear;
}

void ApplyMotorPd(mjModel* m, const MotorPdConfig& pd) {
  if (pd.kp.empty() && pd.kp_per_gear <= 0) return;
  const int n = static_cast<int>(pd.kp.size()), nd = static_cast<int>(pd.kd.size());
  const auto check_list = [m](const char* field, int size, bool by_rule) {
    if (!by_rule && size != 1 && size != m->nu)
      throw ConfigError(std::string("field 'robot.motor_pd.") + field + "': has " +
                        std::to_string(size) + " entries; allowed 1 or " + std::to_string(m->nu) +
                        " (one per actuator)");
  };
  check_list("kp", n, pd.kp_per_gear > 0);
  check_list("kd", nd, pd.kd_per_kp > 0);
  for (int i = 0; i < m->nu; ++i) {
    const int j = m->actuator_trnid[2 * i];
    const char* name = mj_id2name(m, mjOBJ_ACTUATOR, i);
    const std::string who = name && *name ? name : "actuator " + std::to_string(i);
    if (m->actuator_trntype[i] != mjTRN_JOINT || m->actuator_biastype[i] != mjBIAS_NONE ||
        m->actuator_gaintype[i] != mjGAIN_FIXED || m->actuator_dyntype[i] != mjDYN_NONE ||
        (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE))
      throw ConfigError("field 'robot.motor_pd': '" + who +
                        "' is not a torque motor on a hinge or slide joint");
    const double g = m->actuator_gear[6 * i], gain = m->actuator_gainprm[i * mjNGAIN];
    const double kp = pd.kp_per_gear > 0 ? pd.kp_per_gear * std::abs(g) : pd.kp[n == 1 ? 0 : i];
    const double kd = pd.kd_per_kp > 0 ? pd.kd_per_kp * kp : pd.kd[nd == 1 ? 0 : i];
    double* fr = m->actuator_forcerange + 2 * i;
    const double* cr = m->actuator_ctrlrange + 2 * i;
    // Force limit: the motor's own, gain * ctrlrange (tightened by a force range it had).
    double lo = std::min(gain * cr[0], gain * cr[1]), hi = std::max(gain * cr[0], gain * cr[1]);
    if (m->actuator_forcelimited[i]) lo = std::max(lo, fr[0]), hi = std::min(hi, fr[1]);
    fr[0] = lo, fr[1] = hi;
    m->actuator_forcelimited[i] = 1;
    // force = kp/g u - kp/g^2 (g q) - kd/g^2 (g qdot): joint torque g * force = kp (u - q) - kd
    // qdot.
    m->actuator_gainprm[i * mjNGAIN] = kp / g;
    m->actuator_biastype[i] = mjBIAS_AFFINE;
    double* b = m->actuator_biasprm + i * mjNBIAS;
    b[0] = 0, b[1] = -kp / (g * g), b[2] = -kd / (g * g);
    double* c = m->actuator_ctrlrange + 2 * i;
    if (m->jnt_limited[j]) {
      c[0] = m->jnt_range[2 * j], c[1] = m->jnt_range[2 * j + 1];
    } else {
      c[0] = -mjPI, c[1] = mjPI;
    }
    m->actuator_ctrllimited[i] = 1;
    for (int k = 0; k < m->nkey; ++k)
      m->key_ctrl[k * m->nu + i] = m->key_qpos[k * m->nq + m->jnt_qposadr[j]];
  }
}

RobotDescription RobotDescription::FromModel(const mjModel* m, const RobotConfig& config,
                                             const std::string& who, const std::string& object) {
  RobotDescription r;
  r.root_body = FindRoot(m, config, who);
  if (const char* n = mj_id2name(m, mjOBJ_BODY, r.root_body)) r.root_name = n;
  if (HasFreeJoint(m, r.root_body)) {
    r.root_joint = m->body_jntadr[r.root_body];
    r.root_qpos = m->jnt_qposadr[r.root_joint];
    r.root_dof = m->jnt_dofadr[r.root_joint];
  }
  if (m->nu < 1) throw ConfigError(who + ": the model has no actuators");
  if (m->nu > kMaxJoints)
    throw ConfigError(who + ": the model has " + std::to_string(m->nu) + " actuators; at most " +
                      std::to_string(kMaxJoints) + " are supported");
  for (int i = 0; i < m->nu; ++i) {
    const int j = m->actuator_trnid[2 * i];
    if (m->actuator_trntype[i] != mjTRN_JOINT ||
        (m->jnt_type[j] != mjJNT_HINGE && m->jnt_type[j] != mjJNT_SLIDE))
      throw ConfigError(who + ": actuator " + std::to_string(i) +
                        " does not drive a hinge or slide joint");
    r.joint.push_back(j);
    r.joint_qpos.push_back(m->jnt_qposadr[j]);
    r.joint_dof.push_back(m->jnt_dofadr[j]);
    double kp = 0, kd = 0;
    ActuatorServoGains(m, i, &kp, &kd);
    r.kp.push_back(kp);
    r.kd.push_back(kd);
    const bool servo = ActuatorIsServo(m, i);
    r.servo.push_back(servo);
    r.torque_per_ctrl.push_back(servo ? 0.0
                                      : m->actuator_gainprm[i * mjNGAIN] * m->actuator_gear[6 * i]);
  }
  std::vector<int> feet;
  if (config.feet.empty()) {
    if (r.floating()) feet = DefaultFeet(m, r.root_body);  // a fixed base has no feet by default
  } else {
    for (const std::string& name : config.feet) {
      const int g = mj_name2id(m, mjOBJ_GEOM, name.c_str());
      if (g < 0 || !Below(m, m->geom_bodyid[g], r.root_body))
        throw ConfigError(who + ": field 'robot.feet': no geom '" + name +
                          "' on the robot (named geoms: " + ModelNames(m, mjOBJ_GEOM, m->ngeom) +
                          ")");
      feet.push_back(g);
    }
  }
  if (static_cast<int>(feet.size()) > kMaxFeet)
    throw ConfigError(who + ": the robot has " + std::to_string(feet.size()) + " feet; at most " +
                      std::to_string(kMaxFeet) + " are supported");
  for (std::size_t f = 0; f < feet.size(); ++f) {
    LegDescription leg;
    leg.foot_geom = feet[f];
    const char* n = mj_id2name(m, mjOBJ_GEOM, feet[f]);
    leg.name = n && *n ? n : "leg" + std::to_string(f);
    for (int b = m->geom_bodyid[feet[f]]; b != r.root_body && b > 0; b = m->body_parentid[b])
      leg.bodies.insert(leg.bodies.begin(), b);
    for (int i = 0; i < m->nu; ++i)
      for (int b : leg.bodies)
        if (m->jnt_bodyid[r.joint[i]] == b) leg.actuators.push_back(i);
    r.legs.push_back(leg);
  }
  const int ob = object.empty() ? -1 : mj_name2id(m, mjOBJ_BODY, object.c_str());
  const int coords = ob >= 0 && ob != r.root_body ? WorldPositionCoords(m, ob) : 0;
  if (coords > 0) {
    r.object_qpos = m->jnt_qposadr[m->body_jntadr[ob]];
    r.object_dof = m->jnt_dofadr[m->body_jntadr[ob]];
    r.object_coords = coords;
  }
  return r;
}

void RobotDescription::RequireFloating(const std::string& who, const std::string& what) const {
  if (!floating())
    throw ConfigError(who + ": " + what + " needs a floating base; the robot's root body '" +
                      root_name + "' is welded to the world");
}

int WorldPositionCoords(const mjModel* m, int body) {
  if (HasFreeJoint(m, body)) return 3;
  const int j = m->body_jntadr[body];
  if (j < 0 || m->body_jntnum[body] < 2 || m->body_parentid[body] != 0) return 0;
  for (int k = 0; k < 2; ++k) {
    const double* a = m->jnt_axis + 3 * (j + k);
    if (m->jnt_type[j + k] != mjJNT_SLIDE || a[k] != 1 || m->qpos0[m->jnt_qposadr[j + k]] != 0 ||
        m->body_pos[3 * body + k] != 0)
      return 0;
  }
  return 2;
}

}  // namespace wbmppi
