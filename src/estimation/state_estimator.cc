#include "wbmppi/estimation/state_estimator.h"

#include <cmath>

#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {

using Vec3 = StateEstimator::Vec3;
using Mat3 = Eigen::Matrix3d;

Mat3 Skew(const Vec3& w) {
  Mat3 s;
  s << 0, -w.z(), w.y(), w.z(), 0, -w.x(), -w.y(), w.x(), 0;
  return s;
}

Eigen::Quaterniond Exp(const Vec3& dtheta) {
  const double a = dtheta.norm();
  if (a < 1e-12)
    return Eigen::Quaterniond(1, 0.5 * dtheta.x(), 0.5 * dtheta.y(), 0.5 * dtheta.z()).normalized();
  const Vec3 axis = dtheta / a;
  return Eigen::Quaterniond(Eigen::AngleAxisd(a, axis));
}

// Rotation vector of a unit quaternion (shortest way).
Vec3 Log(Eigen::Quaterniond q) {
  if (q.w() < 0) q.coeffs() = -q.coeffs();
  const double s = q.vec().norm();
  if (s < 1e-12) return 2 * q.vec();
  return 2 * std::atan2(s, q.w()) * q.vec() / s;
}

}  // namespace

double RollingSphereRadius(const mjModel* m, const RobotDescription& robot) {
  if (robot.object_coords != 3) return 0;
  for (int j = 0; j < m->njnt; ++j) {
    if (m->jnt_type[j] != mjJNT_FREE || m->jnt_qposadr[j] != robot.object_qpos) continue;
    const int b = m->jnt_bodyid[j];
    if (m->body_geomnum[b] != 1) return 0;
    const int g = m->body_geomadr[b];
    const double* c = m->geom_pos + 3 * g;
    if (m->geom_type[g] != mjGEOM_SPHERE || c[0] != 0 || c[1] != 0 || c[2] != 0) return 0;
    return m->geom_size[3 * g];
  }
  return 0;
}

StateEstimator::StateEstimator(const mjModel* m, const EstimatorConfig& config,
                               const RobotDescription& robot)
    : config_(config), layout_(robot) {
  if (config.enabled) robot.RequireFloating("estimator", "the state estimator");
  model_ = ModelPtr(mj_copyModel(nullptr, m));
  scratch_ = DataPtr(mj_makeData(model_.get()));
  jac_.assign(3 * m->nv, 0.0);
  mj_resetData(model_.get(), scratch_.get());
  object_radius_ = RollingSphereRadius(m, layout_);
}

void StateEstimator::Reset(const double* qpos) {
  const double* r = qpos + layout_.root_qpos;
  p_ = Vec3(r[0], r[1], r[2]);
  q_ = Eigen::Quaterniond(r[3], r[4], r[5], r[6]).normalized();
  v_.setZero();
  b_.setZero();
  P_.setZero();
  P_.diagonal() << Vec3::Constant(1e-4), Vec3::Constant(1e-2), Vec3::Constant(1e-4),
      Vec3::Constant(1e-4);
  for (int i = 0; i < layout_.joints(); ++i) q_joint_[i] = qpos[layout_.joint_qpos[i]];
  if (layout_.object_qpos >= 0)
    box_p_ = Vec3(qpos[layout_.object_qpos], qpos[layout_.object_qpos + 1],
                  layout_.object_coords == 3 ? qpos[layout_.object_qpos + 2] : 0.0);
  // The object at rest, its velocity differenced anew (a ball's spin follows it): nothing from
  // before the reset carries over.
  box_v_.setZero();
  box_time_ = -1;
}

template <int M>
bool StateEstimator::Correct(const Eigen::Matrix<double, M, 1>& innovation,
                             const Eigen::Matrix<double, M, kErrorDim>& H, double noise_std) {
  if (!innovation.allFinite()) {
    ++rejected_;
    return false;
  }
  const Eigen::Matrix<double, M, M> R =
      Eigen::Matrix<double, M, M>::Identity() * (noise_std * noise_std);
  const Eigen::Matrix<double, M, M> S = H * P_ * H.transpose() + R;
  const Eigen::LDLT<Eigen::Matrix<double, M, M>> ldlt(S);
  const double d2 = innovation.dot(ldlt.solve(innovation));
  if (!(d2 <= config_.gate_chi2)) {
    ++rejected_;
    return false;
  }
  const Eigen::Matrix<double, kErrorDim, M> K = ldlt.solve(H * P_).transpose();
  const ErrorMatrix I_KH = ErrorMatrix::Identity() - K * H;
  P_ = I_KH * P_ * I_KH.transpose() + K * R * K.transpose();  // Joseph form
  P_ = 0.5 * (P_ + P_.transpose()).eval();
  Inject(K * innovation);
  return true;
}

void StateEstimator::Inject(const Eigen::Matrix<double, kErrorDim, 1>& dx) {
  p_ += dx.segment<3>(0);
  v_ += dx.segment<3>(3);
  q_ = (q_ * Exp(dx.segment<3>(6))).normalized();
  b_ += dx.segment<3>(9);
}

bool StateEstimator::LegVelocity(const SensorSample& s, Vec3* v_body) {
  const mjModel* m = model_.get();
  mjData* d = scratch_.get();
  // Root at the origin with identity attitude: world frame = body frame.
  for (int i = 0; i < 3; ++i) d->qpos[layout_.root_qpos + i] = 0;
  d->qpos[layout_.root_qpos + 3] = 1;
  for (int i = 4; i < 7; ++i) d->qpos[layout_.root_qpos + i] = 0;
  for (int i = 0; i < layout_.joints(); ++i) d->qpos[layout_.joint_qpos[i]] = s.q[i];
  mj_kinematics(m, d);
  mj_comPos(m, d);
  Vec3 sum = Vec3::Zero();
  int n = 0;
  for (int f = 0; f < layout_.feet(); ++f) {
    if (!s.contact[f]) continue;
    mj_jacGeom(m, d, jac_.data(), nullptr, layout_.legs[f].foot_geom);
    // Every actuated joint: the foot's Jacobian is zero in the columns of joints not on its
    // chain (other legs), so a quadruped's sum is its leg's three, exactly; a humanoid's foot
    // has six joints, and no order of joints by leg is assumed.
    Vec3 jqd = Vec3::Zero();
    for (int k = 0; k < 3; ++k)
      for (int j = 0; j < layout_.joints(); ++j)
        jqd[k] += jac_[k * m->nv + layout_.joint_dof[j]] * s.qd[j];
    const double* x = d->geom_xpos + 3 * layout_.legs[f].foot_geom;
    const Vec3 r(x[0], x[1], x[2]);
    sum += -(omega_.cross(r) + jqd);  // a stance foot does not move: v + w x r + J qd = 0
    ++n;
  }
  if (n == 0) return false;
  *v_body = sum / n;
  return true;
}

void StateEstimator::Update(const SensorSample& s, double dt) {
  // Propagation with the IMU.
  const Vec3 gyro(s.gyro[0], s.gyro[1], s.gyro[2]);
  const Vec3 f(s.accel[0], s.accel[1], s.accel[2]);
  if (gyro.allFinite() && f.allFinite()) {
    omega_ = gyro - b_;
    const Mat3 R = q_.toRotationMatrix();
    const Vec3 a = R * f + Vec3(0, 0, model_->opt.gravity[2]);
    p_ += v_ * dt + 0.5 * a * dt * dt;
    v_ += a * dt;
    q_ = (q_ * Exp(omega_ * dt)).normalized();
    ErrorMatrix F = ErrorMatrix::Identity();
    F.block<3, 3>(0, 3) = Mat3::Identity() * dt;
    F.block<3, 3>(3, 6) = -R * Skew(f) * dt;
    F.block<3, 3>(6, 6) = Mat3::Identity() - Skew(omega_) * dt;
    F.block<3, 3>(6, 9) = -Mat3::Identity() * dt;
    ErrorMatrix Q = ErrorMatrix::Zero();
    Q.diagonal().segment<3>(0).setConstant(1e-8 * dt);
    Q.diagonal().segment<3>(3).setConstant(config_.accel_noise * config_.accel_noise * dt);
    Q.diagonal().segment<3>(6).setConstant(config_.gyro_noise * config_.gyro_noise * dt);
    Q.diagonal().segment<3>(9).setConstant(config_.bias_walk * config_.bias_walk * dt);
    P_ = F * P_ * F.transpose() + Q;
  } else {
    ++rejected_;
  }
  for (int i = 0; i < layout_.joints(); ++i) {
    if (std::isfinite(s.q[i])) q_joint_[i] = s.q[i];
    if (std::isfinite(s.qd[i])) qd_joint_[i] = s.qd[i];
  }
  // Leg kinematics: body velocity from stance feet; z = R^T v.
  Vec3 vb;
  if (LegVelocity(s, &vb)) {
    const Mat3 Rt = q_.toRotationMatrix().transpose();
    Eigen::Matrix<double, 3, kErrorDim> H = Eigen::Matrix<double, 3, kErrorDim>::Zero();
    H.block<3, 3>(0, 3) = Rt;
    H.block<3, 3>(0, 6) = Skew(Rt * v_);
    const Vec3 innovation = vb - Rt * v_;
    Correct<3>(innovation, H, config_.leg_velocity_noise);
  }
  // Mocap pose.
  if (s.mocap) {
    const Vec3 pm(s.mocap_position[0], s.mocap_position[1], s.mocap_position[2]);
    const Eigen::Quaterniond qm(s.mocap_quat[0], s.mocap_quat[1], s.mocap_quat[2], s.mocap_quat[3]);
    Eigen::Matrix<double, 6, 1> innovation;
    innovation.segment<3>(0) = pm - p_;
    innovation.segment<3>(3) =
        qm.coeffs().allFinite() ? Log(q_.conjugate() * qm.normalized()) : Vec3::Constant(NAN);
    Eigen::Matrix<double, 6, kErrorDim> H = Eigen::Matrix<double, 6, kErrorDim>::Zero();
    H.block<3, 3>(0, 0).setIdentity();
    H.block<3, 3>(3, 6).setIdentity();
    const double sp = config_.mocap_position_noise, sa = config_.mocap_attitude_noise;
    // Position and attitude have different noise: scale the attitude rows to the position std.
    innovation.segment<3>(3) *= sp / sa;
    H.block<3, 3>(3, 6) *= sp / sa;
    if (Correct<6>(innovation, H, sp)) {
      mocap_rejected_in_row_ = 0;
    } else if (pm.allFinite() && qm.coeffs().allFinite()) {
      // Rejected but finite: if the rejected samples agree with each other, the estimate has
      // drifted (e.g. through a dropout), not the measurement: re-anchor after a few of them.
      const bool consistent = mocap_rejected_in_row_ == 0 || (pm - last_rejected_p_).norm() < 0.05;
      mocap_rejected_in_row_ = consistent ? mocap_rejected_in_row_ + 1 : 1;
      last_rejected_p_ = pm;
      if (mocap_rejected_in_row_ >= config_.mocap_reset_after) {
        p_ = pm;
        q_ = qm.normalized();
        P_.block<3, 3>(0, 0) = Mat3::Identity() * sp * sp;
        P_.block<3, 3>(6, 6) = Mat3::Identity() * sa * sa;
        P_.block<3, 9>(0, 3).setZero();
        P_.block<9, 3>(3, 0).setZero();
        P_.block<3, 3>(6, 9).setZero();
        P_.block<3, 3>(9, 6).setZero();
        P_.block<3, 3>(3, 6).setZero();
        P_.block<3, 3>(6, 3).setZero();
        mocap_rejected_in_row_ = 0;
      }
    }
    if (layout_.object_qpos >= 0) {
      const Vec3 bp(s.box_position[0], s.box_position[1], s.box_position[2]);
      if (bp.allFinite()) {
        if (box_time_ >= 0 && s.time > box_time_)
          box_v_ = 0.7 * box_v_ + 0.3 * (bp - box_p_) / (s.time - box_time_);
        box_p_ = bp;
        box_time_ = s.time;
      }
    }
  }
}

void StateEstimator::State(double* qpos, double* qvel) const {
  const mjModel* m = model_.get();
  mju_copy(qpos, m->qpos0, m->nq);
  mju_zero(qvel, m->nv);
  double* r = qpos + layout_.root_qpos;
  for (int i = 0; i < 3; ++i) r[i] = p_[i];
  r[3] = q_.w();
  r[4] = q_.x();
  r[5] = q_.y();
  r[6] = q_.z();
  for (int i = 0; i < 3; ++i) qvel[layout_.root_dof + i] = v_[i];
  for (int i = 0; i < 3; ++i) qvel[layout_.root_dof + 3 + i] = omega_[i];
  for (int i = 0; i < layout_.joints(); ++i) {
    qpos[layout_.joint_qpos[i]] = q_joint_[i];
    qvel[layout_.joint_dof[i]] = qd_joint_[i];
  }
  if (layout_.object_qpos >= 0) {
    for (int i = 0; i < layout_.object_coords; ++i) qpos[layout_.object_qpos + i] = box_p_[i];
    for (int i = 0; i < layout_.object_coords; ++i) qvel[layout_.object_dof + i] = box_v_[i];
    if (object_radius_ > 0) {
      // Spin that rolls without slipping on a level floor: v = w x (r z), so w = (-vy, vx, 0) / r
      // in the world; a free joint's angular velocity is in the body's frame (its orientation
      // here: qpos's, as written above).
      const double w_world[3] = {-box_v_[1] / object_radius_, box_v_[0] / object_radius_, 0};
      const double* q = qpos + layout_.object_qpos + 3;
      const double q_inverse[4] = {q[0], -q[1], -q[2], -q[3]};
      mju_rotVecQuat(qvel + layout_.object_dof + 3, w_world, q_inverse);
    }
  }
}

template bool StateEstimator::Correct<3>(const Eigen::Matrix<double, 3, 1>&,
                                         const Eigen::Matrix<double, 3, kErrorDim>&, double);
template bool StateEstimator::Correct<6>(const Eigen::Matrix<double, 6, 1>&,
                                         const Eigen::Matrix<double, 6, kErrorDim>&, double);

}  // namespace wbmppi
