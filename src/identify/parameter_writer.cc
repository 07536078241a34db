#include "wbmppi/identify/parameter_writer.h"

#include <algorithm>

#include "wbmppi/config/config_error.h"
#include "wbmppi/plant/contact_pairs.h"
#include "wbmppi/plant/perturbation.h"
#include "wbmppi/plant/scene.h"

namespace wbmppi {

ParameterWriter::ParameterWriter(const mjModel* base, int root_body, const IdentifyConfig& config)
    : base_(mj_copyModel(nullptr, base)), root_(root_body) {
  std::copy(config.payload_offset.begin(), config.payload_offset.end(), payload_offset_);
  int top = 0;
  for (int g = 0; g < base->ngeom; ++g) {
    top = std::max(top, base->geom_priority[g]);
    if (IsGroundGeom(base, g)) ground_.push_back(g);
  }
  ground_priority_ = top + 1;
  box_floor_pair_ = mj_name2id(base, mjOBJ_PAIR, kSceneBoxFloorPair);
  if (config.floor_friction && ground_.empty())
    throw ConfigError(
        "field 'identify.floor_friction': the model has no ground geom (named floor, terrain or "
        "stepI) whose friction could be estimated");
}

void ParameterWriter::Write(mjModel* m, mjData* scratch, const double value[kIdentifiedParameters],
                            const bool apply[kIdentifiedParameters]) const {
  const mjModel* b = base_.get();
  const int r = root_;
  m->body_mass[r] = b->body_mass[r];
  mju_copy3(m->body_ipos + 3 * r, b->body_ipos + 3 * r);
  mju_copy3(m->body_inertia + 3 * r, b->body_inertia + 3 * r);
  mju_copy4(m->body_iquat + 4 * r, b->body_iquat + 4 * r);
  const double payload = value[static_cast<int>(IdentifiedParameter::kPayload)];
  if (apply[static_cast<int>(IdentifiedParameter::kPayload)] && payload > 0) {
    constexpr int x = static_cast<int>(IdentifiedParameter::kPayloadX);
    constexpr int y = static_cast<int>(IdentifiedParameter::kPayloadY);
    const double at[3] = {apply[x] ? value[x] : payload_offset_[0],
                          apply[y] ? value[y] : payload_offset_[1], payload_offset_[2]};
    AddPointMass(m, r, payload, at);
  }
  const bool gain = apply[static_cast<int>(IdentifiedParameter::kKpScale)];
  const double kp = gain ? value[static_cast<int>(IdentifiedParameter::kKpScale)] : 1.0;
  for (int i = 0; i < m->nu; ++i) {
    m->actuator_gainprm[mjNGAIN * i] = b->actuator_gainprm[mjNGAIN * i] * kp;
    if (m->actuator_biastype[i] == mjBIAS_AFFINE)
      m->actuator_biasprm[mjNBIAS * i + 1] = b->actuator_biasprm[mjNBIAS * i + 1] * kp;
  }
  const bool friction = apply[static_cast<int>(IdentifiedParameter::kFloorFriction)];
  const double mu = value[static_cast<int>(IdentifiedParameter::kFloorFriction)];
  for (int g : ground_) {
    m->geom_friction[3 * g] = friction ? mu : b->geom_friction[3 * g];
    m->geom_priority[g] = friction ? ground_priority_ : b->geom_priority[g];
  }
  if (box_floor_pair_ >= 0)
    for (int k = 0; k < 2; ++k)
      m->pair_friction[5 * box_floor_pair_ + k] =
          friction ? mu : b->pair_friction[5 * box_floor_pair_ + k];
  RefreshDeclaredPairs(m);
  mj_setConst(m, scratch);
}

}  // namespace wbmppi
