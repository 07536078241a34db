#pragma once
// The controller's status as key/value strings (diagnostic_msgs/KeyValue over DDS and ROS 1),
// written and read in one place for both.

#include <string>
#include <utility>
#include <vector>

#include "wbmppi/bridge/transport.h"

namespace wbmppi {

/// The fields of `s` as (key, value) pairs, in a fixed order. The final goal is included
/// when s.has_goal. Not for the hot path (status_rate_hz, and on a change).
std::vector<std::pair<std::string, std::string>> StatusFields(const ControllerStatus& s);

/// Reads a status field by field: Field() for each (key, value), unknown keys ignored, then
/// Finish(), which sets has_goal only if both final goal fields were read and
/// finite.
class StatusFieldReader {
 public:
  explicit StatusFieldReader(ControllerStatus* s) : s_(s) { *s_ = ControllerStatus(); }
  void Field(const std::string& key, const char* value);
  void Finish();

 private:
  ControllerStatus* s_;
  unsigned goal_fields_ = 0;  // bit k: goal key k read with a finite number
};

}  // namespace wbmppi
