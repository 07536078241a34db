#pragma once
/// @file
/// The map from one model's state layout to another's: the plant's state handed to a planner
/// model that simulates part of the world in fewer coordinates (docs/PERFORMANCE.md, the planar
/// box).
///
/// Joints are matched by name. A joint of the target model takes the same-named joint of the
/// source model if both have the same type (its qpos and qvel are copied). A body of the target
/// model whose joints are slides along world axes followed by at most one hinge about the world's
/// vertical (a planar body: x, y, yaw), and whose same-named body in the source model has a free
/// joint, takes that free body's pose projected onto its joints: positions along the slide axes,
/// yaw about the vertical, and the matching velocity components; height, roll and pitch are
/// dropped. Both models must have the same actuators.

#include <mujoco/mujoco.h>

#include <vector>

namespace wbmppi {

class StateMap {
 public:
  /// The identity map of `model` (no copies are made by users that check identity()).
  explicit StateMap(const mjModel* model);
  /// The map from `from`'s layout to `to`'s. Throws ConfigError naming the first joint of `to` that
  /// has no counterpart in `from`, or the sizes that differ.
  StateMap(const mjModel* from, const mjModel* to);

  /// True when both layouts are the same (same joints in the same order): Map copies.
  bool identity() const { return identity_; }
  int nq() const { return nq_; }  ///< target qpos size
  int nv() const { return nv_; }  ///< target qvel size

  /// Writes the state (qpos, qvel) of the source layout as the target layout's (to_qpos: nq(),
  /// to_qvel: nv()). Allocation-free.
  void Map(const double* qpos, const double* qvel, double* to_qpos, double* to_qvel) const;

 private:
  struct Copy {
    int qpos_from, qpos_to, nq, dof_from, dof_to, nv;
  };
  struct Planar {
    int qpos_from, dof_from;  ///< the source body's free joint
    int qpos_to, dof_to;      ///< the target joint
    bool hinge;               ///< else a slide
    double axis[3];           ///< slide: unit axis in the world; hinge: +-1 in axis[2]
    double origin[3];         ///< the target body's position at its reference [m]
    double reference;         ///< the joint's qpos at the body's own pose (qpos0, MJCF ref)
  };
  bool identity_ = true;
  int nq_ = 0, nv_ = 0;
  std::vector<Copy> copies_;
  std::vector<Planar> planar_;
};

/// A state's qpos and qvel, not owned.
struct StateView {
  const double* qpos;
  const double* qvel;
};

/// One state in a map's target layout: Set maps into owned buffers, or, for an identity map, only
/// points at its input (which must then outlive the reads). Allocation-free after construction.
class MappedState {
 public:
  explicit MappedState(const StateMap& map) : map_(map), qpos_buf_(map.nq()), qvel_buf_(map.nv()) {}
  void Set(const double* qpos, const double* qvel) {
    if (map_.identity()) {
      qpos_ = qpos;
      qvel_ = qvel;
      return;
    }
    map_.Map(qpos, qvel, qpos_buf_.data(), qvel_buf_.data());
    qpos_ = qpos_buf_.data();
    qvel_ = qvel_buf_.data();
  }
  const double* qpos() const { return qpos_; }
  const double* qvel() const { return qvel_; }

 private:
  const StateMap& map_;
  std::vector<double> qpos_buf_, qvel_buf_;
  const double* qpos_ = nullptr;
  const double* qvel_ = nullptr;
};

}  // namespace wbmppi
