#include "wbmppi/identify/identify_config.h"

namespace wbmppi {

const char* IdentifiedParameterName(int p) {
  static const char* const kNames[kIdentifiedParameters] = {"payload_kg",     "kp_scale",
                                                            "floor_friction", "actuation_delay_s",
                                                            "payload_x_m",    "payload_y_m"};
  return p >= 0 && p < kIdentifiedParameters ? kNames[p] : "?";
}

bool IdentifyConfig::Estimates(int p) const {
  switch (static_cast<IdentifiedParameter>(p)) {
    case IdentifiedParameter::kPayload:
      return payload;
    case IdentifiedParameter::kKpScale:
      return kp_scale;
    case IdentifiedParameter::kFloorFriction:
      return floor_friction;
    case IdentifiedParameter::kDelay:
      return actuation_delay;
    case IdentifiedParameter::kPayloadX:
    case IdentifiedParameter::kPayloadY:
      return payload && payload_offset_xy;
  }
  return false;
}

bool IdentifyConfig::Plans(int p) const {
  if (!plan_on_estimate || !Estimates(p)) return false;
  switch (static_cast<IdentifiedParameter>(p)) {
    case IdentifiedParameter::kPayload:
    case IdentifiedParameter::kPayloadX:
    case IdentifiedParameter::kPayloadY:
      return plan_payload;
    case IdentifiedParameter::kKpScale:
      return plan_kp_scale;
    case IdentifiedParameter::kFloorFriction:
      return plan_floor_friction;
    case IdentifiedParameter::kDelay:
      return plan_actuation_delay;
  }
  return false;
}

const std::vector<double>& IdentifyConfig::Range(int p) const {
  switch (static_cast<IdentifiedParameter>(p)) {
    case IdentifiedParameter::kPayload:
      return payload_range_kg;
    case IdentifiedParameter::kKpScale:
      return kp_scale_range;
    case IdentifiedParameter::kFloorFriction:
      return floor_friction_range;
    case IdentifiedParameter::kPayloadX:
    case IdentifiedParameter::kPayloadY:
      return payload_offset_range_m;
    case IdentifiedParameter::kDelay:
      break;
  }
  return actuation_delay_range_s;
}

}  // namespace wbmppi
