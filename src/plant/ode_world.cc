#include "wbmppi/plant/ode_world.h"

#include <ode/ode.h>

#include <algorithm>
#include <cstdint>
#include <mutex>
#include <vector>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

namespace {

void InitOde() {
  static std::once_flag once;
  std::call_once(once, [] { dInitODE2(0); });
  dAllocateODEDataForThread(dAllocateMaskAll);
}

void ToOde(const mjtNum* xmat, dMatrix3 R) {
  for (int i = 0; i < 3; ++i) {
    for (int j = 0; j < 3; ++j) R[4 * i + j] = xmat[3 * i + j];
    R[4 * i + 3] = 0;
  }
}

void FromOde(const dReal* R, mjtNum* xmat) {
  for (int i = 0; i < 3; ++i)
    for (int j = 0; j < 3; ++j) xmat[3 * i + j] = R[4 * i + j];
}

}  // namespace

struct OdeWorld::Impl {
  OdeConfig config;
  dWorldID world = nullptr;
  dSpaceID space = nullptr;
  dJointGroupID contact_group = nullptr;
  std::vector<dBodyID> body;    // per MuJoCo body; nullptr for the world
  std::vector<dJointID> joint;  // per MuJoCo joint; nullptr for free joints
  std::vector<dGeomID> geoms;
  const mjModel* model = nullptr;
  std::vector<dContact> scratch;
  int contact_count = 0;

  ~Impl() {
    if (contact_group) dJointGroupDestroy(contact_group);
    if (space) dSpaceDestroy(space);  // destroys its geoms
    if (world) dWorldDestroy(world);
  }

  static void Near(void* data, dGeomID o1, dGeomID o2) {
    static_cast<Impl*>(data)->Collide(o1, o2);
  }

  void Collide(dGeomID o1, dGeomID o2) {
    const mjModel* m = model;
    const int g1 = static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(o1)));
    const int g2 = static_cast<int>(reinterpret_cast<std::intptr_t>(dGeomGetData(o2)));
    const int b1 = m->geom_bodyid[g1], b2 = m->geom_bodyid[g2];
    if (b1 == b2) return;
    const dBodyID d1 = dGeomGetBody(o1), d2 = dGeomGetBody(o2);
    if (!d1 && !d2) return;
    if (!((m->geom_contype[g1] & m->geom_conaffinity[g2]) ||
          (m->geom_contype[g2] & m->geom_conaffinity[g1])))
      return;
    // MuJoCo's parent-child filter (not for the world body).
    if ((b1 != 0 && b2 != 0) && (m->body_parentid[b1] == b2 || m->body_parentid[b2] == b1)) return;
    const int n = dCollide(o1, o2, config.max_contacts, &scratch[0].geom, sizeof(dContact));
    // MuJoCo's rule: the geom of higher priority imposes its friction, else the larger one.
    const int p1 = m->geom_priority[g1], p2 = m->geom_priority[g2];
    const double mu = p1 > p2   ? m->geom_friction[3 * g1]
                      : p2 > p1 ? m->geom_friction[3 * g2]
                                : std::max(m->geom_friction[3 * g1], m->geom_friction[3 * g2]);
    for (int i = 0; i < n; ++i) {
      dContact& c = scratch[i];
      c.surface.mode = dContactApprox1 | dContactSoftERP | dContactSoftCFM;
      c.surface.mu = mu;
      c.surface.soft_erp = config.contact_erp;
      c.surface.soft_cfm = config.contact_cfm;
      const dJointID j = dJointCreateContact(world, contact_group, &c);
      dJointAttach(j, d1, d2);
      ++contact_count;
    }
  }
};

OdeWorld::OdeWorld(const mjModel* m, const mjData* d, const OdeConfig& config)
    : impl_(std::make_unique<Impl>()) {
  InitOde();
  Impl& w = *impl_;
  w.config = config;
  w.model = m;
  w.scratch.resize(config.max_contacts);
  w.world = dWorldCreate();
  dWorldSetGravity(w.world, m->opt.gravity[0], m->opt.gravity[1], m->opt.gravity[2]);
  dWorldSetERP(w.world, 0.2);
  dWorldSetCFM(w.world, 1e-9);
  dWorldSetQuickStepNumIterations(w.world, config.iterations);
  dWorldSetAutoDisableFlag(w.world, 0);
  w.space = dHashSpaceCreate(nullptr);
  w.contact_group = dJointGroupCreate(0);

  // Build at qpos0, where every hinge angle is its reference (ODE measures angles from the pose at
  // which the axis is set).
  DataPtr zero(mj_makeData(m));
  mj_kinematics(m, zero.get());
  w.body.assign(m->nbody, nullptr);
  for (int b = 1; b < m->nbody; ++b) {
    if (m->body_mass[b] <= 0)
      throw ConfigError("plant.engine 'ode': body " + std::to_string(b) + " has no mass");
    w.body[b] = dBodyCreate(w.world);
    dMass mass;
    dMassSetZero(&mass);
    dMassSetParameters(&mass, m->body_mass[b], 0, 0, 0, m->body_inertia[3 * b],
                       m->body_inertia[3 * b + 1], m->body_inertia[3 * b + 2], 0, 0, 0);
    dBodySetMass(w.body[b], &mass);
    dBodySetPosition(w.body[b], zero->xipos[3 * b], zero->xipos[3 * b + 1], zero->xipos[3 * b + 2]);
    dMatrix3 R;
    ToOde(zero->ximat + 9 * b, R);
    dBodySetRotation(w.body[b], R);
  }
  w.joint.assign(m->njnt, nullptr);
  for (int j = 0; j < m->njnt; ++j) {
    const int b = m->jnt_bodyid[j];
    if (m->jnt_type[j] == mjJNT_FREE) {
      if (m->body_parentid[b] != 0)
        throw ConfigError("plant.engine 'ode': free joints only on top-level bodies");
      continue;
    }
    if (m->jnt_type[j] != mjJNT_HINGE)
      throw ConfigError("plant.engine 'ode': only hinge and free joints are supported (joint " +
                        std::to_string(j) + ")");
    if (m->body_jntnum[b] != 1)
      throw ConfigError("plant.engine 'ode': one joint per body expected (body " +
                        std::to_string(b) + ")");
    const dJointID h = dJointCreateHinge(w.world, nullptr);
    dJointAttach(h, w.body[b], w.body[m->body_parentid[b]]);
    dJointSetHingeAnchor(h, zero->xanchor[3 * j], zero->xanchor[3 * j + 1],
                         zero->xanchor[3 * j + 2]);
    dJointSetHingeAxis(h, zero->xaxis[3 * j], zero->xaxis[3 * j + 1], zero->xaxis[3 * j + 2]);
    if (m->jnt_limited[j]) {
      const double ref = m->qpos0[m->jnt_qposadr[j]];
      dJointSetHingeParam(h, dParamLoStop, m->jnt_range[2 * j] - ref);
      dJointSetHingeParam(h, dParamHiStop, m->jnt_range[2 * j + 1] - ref);
    }
    const double friction = m->dof_frictionloss[m->jnt_dofadr[j]];
    if (friction > 0) {  // Coulomb joint friction: a zero-velocity motor of limited force
      dJointSetHingeParam(h, dParamVel, 0.0);
      dJointSetHingeParam(h, dParamFMax, friction);
    }
    w.joint[j] = h;
  }
  for (int g = 0; g < m->ngeom; ++g) {
    if (!m->geom_contype[g] && !m->geom_conaffinity[g]) continue;  // visual only
    const mjtNum* s = m->geom_size + 3 * g;
    const mjtNum* p = zero->geom_xpos + 3 * g;
    const mjtNum* x = zero->geom_xmat + 9 * g;
    dGeomID geom = nullptr;
    switch (m->geom_type[g]) {
      case mjGEOM_PLANE:
        if (m->geom_bodyid[g] != 0) throw ConfigError("plant.engine 'ode': planes must be static");
        geom = dCreatePlane(w.space, x[2], x[5], x[8], x[2] * p[0] + x[5] * p[1] + x[8] * p[2]);
        break;
      case mjGEOM_SPHERE:
        geom = dCreateSphere(w.space, s[0]);
        break;
      case mjGEOM_CAPSULE:
        geom = dCreateCapsule(w.space, s[0], 2 * s[1]);
        break;
      case mjGEOM_CYLINDER:
        geom = dCreateCylinder(w.space, s[0], 2 * s[1]);
        break;
      case mjGEOM_BOX:
        geom = dCreateBox(w.space, 2 * s[0], 2 * s[1], 2 * s[2]);
        break;
      default:
        throw ConfigError("plant.engine 'ode': geom " + std::to_string(g) + " has type " +
                          std::to_string(m->geom_type[g]) +
                          ", not one of plane, sphere, capsule, cylinder, box (height fields "
                          "are MuJoCo only)");
    }
    dGeomSetData(geom, reinterpret_cast<void*>(static_cast<std::intptr_t>(g)));
    if (m->geom_type[g] != mjGEOM_PLANE) {
      dMatrix3 R;
      ToOde(x, R);
      const int b = m->geom_bodyid[g];
      if (b == 0) {
        dGeomSetPosition(geom, p[0], p[1], p[2]);
        dGeomSetRotation(geom, R);
      } else {
        dGeomSetBody(geom, w.body[b]);
        dGeomSetOffsetWorldPosition(geom, p[0], p[1], p[2]);
        dGeomSetOffsetWorldRotation(geom, R);
      }
    }
    w.geoms.push_back(geom);
  }

  // Start in the state of d: every body's COM pose and velocity.
  for (int b = 1; b < m->nbody; ++b) {
    dBodySetPosition(w.body[b], d->xipos[3 * b], d->xipos[3 * b + 1], d->xipos[3 * b + 2]);
    dMatrix3 R;
    ToOde(d->ximat + 9 * b, R);
    dBodySetRotation(w.body[b], R);
    mjtNum v[6];
    mj_objectVelocity(m, d, mjOBJ_BODY, b, v, 0);  // (rot, lin) at the COM, world frame
    dBodySetAngularVel(w.body[b], v[0], v[1], v[2]);
    dBodySetLinearVel(w.body[b], v[3], v[4], v[5]);
  }
}

OdeWorld::~OdeWorld() = default;

int OdeWorld::contacts() const { return impl_->contact_count; }

void OdeWorld::Step(const mjModel* m, mjData* d) {
  Impl& w = *impl_;
  const double h = m->opt.timestep / w.config.substeps;
  for (int sub = 0; sub < w.config.substeps; ++sub) {
    // Position servos, joint damping and applied joint forces at this substep's state.
    for (int j = 0; j < m->njnt; ++j) {
      if (!w.joint[j]) continue;
      const int dof = m->jnt_dofadr[j];
      const double q = dJointGetHingeAngle(w.joint[j]) + m->qpos0[m->jnt_qposadr[j]];
      const double qd = dJointGetHingeAngleRate(w.joint[j]);
      double tau = -m->dof_damping[dof] * qd + d->qfrc_applied[dof];
      for (int i = 0; i < m->nu; ++i) {
        if (m->actuator_trntype[i] != mjTRN_JOINT || m->actuator_trnid[2 * i] != j) continue;
        double u = d->ctrl[i];
        if (m->actuator_ctrllimited[i])
          u = std::clamp(u, m->actuator_ctrlrange[2 * i], m->actuator_ctrlrange[2 * i + 1]);
        double f = m->actuator_gainprm[mjNGAIN * i] * u + m->actuator_biasprm[mjNBIAS * i] +
                   m->actuator_biasprm[mjNBIAS * i + 1] * q +
                   m->actuator_biasprm[mjNBIAS * i + 2] * qd;
        if (m->actuator_forcelimited[i])
          f = std::clamp(f, m->actuator_forcerange[2 * i], m->actuator_forcerange[2 * i + 1]);
        tau += m->actuator_gear[6 * i] * f;
      }
      dJointAddHingeTorque(w.joint[j], tau);
    }
    for (int b = 1; b < m->nbody; ++b) {
      const mjtNum* f = d->xfrc_applied + 6 * b;
      if (f[0] || f[1] || f[2]) dBodyAddForce(w.body[b], f[0], f[1], f[2]);
      if (f[3] || f[4] || f[5]) dBodyAddTorque(w.body[b], f[3], f[4], f[5]);
    }
    w.contact_count = 0;
    dSpaceCollide(w.space, &w, &Impl::Near);
    if (w.config.quickstep)
      dWorldQuickStep(w.world, h);
    else
      dWorldStep(w.world, h);
    dJointGroupEmpty(w.contact_group);
  }

  // Mirror into MuJoCo's layout.
  for (int j = 0; j < m->njnt; ++j) {
    const int qa = m->jnt_qposadr[j], da = m->jnt_dofadr[j];
    if (w.joint[j]) {
      d->qpos[qa] = dJointGetHingeAngle(w.joint[j]) + m->qpos0[qa];
      d->qvel[da] = dJointGetHingeAngleRate(w.joint[j]);
      continue;
    }
    // Free joint: body frame = COM frame composed with the inverse of the inertial offset.
    const int b = m->jnt_bodyid[j];
    const dReal* pc = dBodyGetPosition(w.body[b]);
    mjtNum ximat[9], iq[9], xmat[9], xquat[4];
    FromOde(dBodyGetRotation(w.body[b]), ximat);
    mju_quat2Mat(iq, m->body_iquat + 4 * b);
    mju_mulMatMatT(xmat, ximat, iq, 3, 3, 3);  // xmat = ximat * R(iquat)^T
    mju_mat2Quat(xquat, xmat);
    mju_normalize4(xquat);
    mjtNum off[3];
    mju_rotVecMat(off, m->body_ipos + 3 * b, xmat);
    for (int k = 0; k < 3; ++k) d->qpos[qa + k] = pc[k] - off[k];
    for (int k = 0; k < 4; ++k) d->qpos[qa + 3 + k] = xquat[k];
    const dReal* v = dBodyGetLinearVel(w.body[b]);
    const dReal* om = dBodyGetAngularVel(w.body[b]);
    // Linear velocity of the frame origin: v_com + omega x (origin - com).
    const mjtNum r[3] = {-off[0], -off[1], -off[2]}, omega[3] = {om[0], om[1], om[2]};
    mjtNum wxr[3];
    mju_cross(wxr, omega, r);
    for (int k = 0; k < 3; ++k) d->qvel[da + k] = v[k] + wxr[k];
    mju_rotVecMatT(d->qvel + da + 3, omega, xmat);  // angular velocity in the body frame
  }
  d->time += m->opt.timestep;
  mj_forward(m, d);
}

}  // namespace wbmppi
