#pragma once
/// @file
/// A robot's state as the run monitor and the loop core read it: a model, its data and the
/// robot's description in that model. The simulated plant's own state, or a controller's estimate
/// of a robot it reaches through a transport.

#include <mujoco/mujoco.h>

#include <string>

#include "wbmppi/robot/robot_description.h"

namespace wbmppi {

/// Pointers only: the view stays valid, and reads the newest state, as long as what it points to
/// lives. The data's positions, orientations and contacts are those of its qpos (a step, or
/// mj_fwdPosition after setting qpos).
class RobotStateView {
 public:
  /// @param warnings, first_warning the source's MuJoCo warnings so far (nullptr: none).
  RobotStateView(const mjModel* model, const mjData* data, const RobotDescription& robot,
                 const long* warnings = nullptr, const std::string* first_warning = nullptr)
      : model_(model),
        data_(data),
        robot_(&robot),
        warnings_(warnings),
        first_warning_(first_warning) {}

  const mjModel* model() const { return model_; }
  const mjData* data() const { return data_; }
  const RobotDescription& robot() const { return *robot_; }
  double time() const { return data_->time; }
  /// Root position (x, y, z) [m] in the world (a fixed base: its body's, from the last position
  /// pass).
  const double* root_position() const {
    return robot_->floating() ? data_->qpos + robot_->root_qpos
                              : data_->xpos + 3 * robot_->root_body;
  }
  double root_height() const { return data_->xpos[3 * robot_->root_body + 2]; }
  /// World z component of the root's z axis (1 = upright).
  double root_upright() const { return data_->xmat[9 * robot_->root_body + 8]; }
  /// Box position (x, y, z) [m], or nullptr if the model has no free object.
  const double* box_position() const {
    return robot_->object_qpos >= 0 ? data_->qpos + robot_->object_qpos : nullptr;
  }
  /// MuJoCo warnings the source raised so far, and the first one's text ("" if none).
  long warnings() const { return warnings_ ? *warnings_ : 0; }
  const std::string& first_warning() const {
    static const std::string none;
    return first_warning_ ? *first_warning_ : none;
  }

 private:
  const mjModel* model_;
  const mjData* data_;
  const RobotDescription* robot_;
  const long* warnings_;
  const std::string* first_warning_;
};

}  // namespace wbmppi
