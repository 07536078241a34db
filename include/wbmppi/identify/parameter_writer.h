#pragma once
/// @file
/// Writes identified parameter values (payload and its position, gain scale, floor friction) into a
/// model whose structure equals a base model's, allocation-free, exactly as plant.perturb applies
/// the same values to the plant: the identifier's candidate models and the planner model take them
/// so.

#include <mujoco/mujoco.h>

#include <vector>

#include "wbmppi/identify/identify_config.h"
#include "wbmppi/plant/mujoco_model.h"

namespace wbmppi {

class ParameterWriter {
 public:
  /// @param base the model the values are applied to (copied: every Write starts from it).
  /// @param root_body the body that carries the payload. Throws ConfigError naming
  /// identify.floor_friction when it is estimated and `base` has no ground geom.
  ParameterWriter(const mjModel* base, int root_body, const IdentifyConfig& config);

  /// Restores m's payload, gain and friction fields from the base, applies value[p] for each
  /// parameter p with apply[p] (IdentifiedParameter order; the delay is not a model field), and
  /// recomputes m's derived constants with `scratch` (a data of m). Allocation-free.
  void Write(mjModel* m, mjData* scratch, const double value[kIdentifiedParameters],
             const bool apply[kIdentifiedParameters]) const;

 private:
  ModelPtr base_;
  int root_;
  double payload_offset_[3];
  std::vector<int> ground_;  // ground geoms
  int box_floor_pair_ = -1;  // the box-floor pair, whose friction is the floor's too
  int ground_priority_ = 0;  // above every geom's, as plant.perturb sets it
};

}  // namespace wbmppi
