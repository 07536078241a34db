#pragma once
// The pieces every DDS profile shares (Cyclone DDS's C API): a participant on the configured
// domain and interface, readers and writers with the configured QoS and one waitset, taking
// samples on loan, value checks, stamps, and the status as a DiagnosticArray. Private to the
// bridge.

#include <dds/dds.h>
#include <mujoco/mujoco.h>

#include <array>
#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "joint_bounds.h"
#include "ros2_msgs.h"
#include "wbmppi/bridge/bridge_config.h"
#include "wbmppi/bridge/messages.h"
#include "wbmppi/bridge/transport.h"

namespace wbmppi::dds {

inline constexpr int kBatch = 16;  // samples taken per dds_take

// A participant on the configured domain (and, with `interface`, a domain restricted to it).
class Participant {
 public:
  explicit Participant(const DdsConfig& c);
  ~Participant();
  Participant(const Participant&) = delete;
  Participant& operator=(const Participant&) = delete;
  dds_entity_t get() const { return participant_; }

 private:
  void Release();
  int domain_id_;
  bool shared_domain_ = false;
  dds_entity_t participant_ = 0;
};

// Readers and writers with the configured QoS, and a waitset over the readers.
class Endpoints {
 public:
  explicit Endpoints(const DdsConfig& c);
  ~Endpoints();
  Endpoints(const Endpoints&) = delete;
  Endpoints& operator=(const Endpoints&) = delete;
  dds_entity_t Topic(const dds_topic_descriptor_t* type, const std::string& name);
  dds_entity_t Writer(dds_entity_t topic);
  dds_entity_t Reader(dds_entity_t topic);
  // Waits up to timeout_s for data on any reader (returns at once for timeout_s <= 0).
  void Wait(double timeout_s);

 private:
  Participant participant_;
  dds_qos_t* qos_;
  dds_entity_t waitset_ = 0;
};

// Takes every valid sample on `reader`, in order, calling f(sample, info). Returns the count.
template <class T, class F>
int TakeAll(dds_entity_t reader, F&& f) {
  int total = 0;
  while (true) {
    void* samples[kBatch] = {};
    dds_sample_info_t infos[kBatch];
    const int n = dds_take(reader, samples, infos, kBatch, kBatch);
    if (n <= 0) break;
    for (int i = 0; i < n; ++i) {
      if (!infos[i].valid_data) continue;
      f(*static_cast<const T*>(samples[i]), infos[i]);
      ++total;
    }
    dds_return_loan(reader, samples, n);
    if (n < kBatch) break;
  }
  return total;
}

// ConfigError unless `name` can be a DDS topic name; `field` names the config field.
void CheckTopic(const std::string& name, const char* field);

// The model's bounds with bridge.dds's kp_max, kd_max and tau_max.
inline JointBounds BoundsOf(const DdsConfig& c, const mjModel* m, double tolerance_rad = 0.2) {
  return wbmppi::BoundsOf(m, c.kp_max, c.kd_max, c.tau_max, tolerance_rad);
}
std::int64_t StampOf(const builtin_interfaces_msg_dds__Time_& t);  // [us]
builtin_interfaces_msg_dds__Time_ TimeOf(std::int64_t stamp_us);

// nullptr for a valid pose (position within position_max, a unit quaternion), else the field.
const char* CheckPose(const geometry_msgs_msg_dds__PoseStamped_& m, const MessageLimits& l);

// Publishes the controller's status as a DiagnosticArray (not the hot path: it formats strings).
void WriteStatus(dds_entity_t writer, const ControllerStatus& s);
// The status back from a DiagnosticArray (its first status's key/values).
bool ReadStatus(const diagnostic_msgs_msg_dds__DiagnosticArray_& m, ControllerStatus* s);

// The mocap poses in (the robot's on mocap_topic, the box's on box_topic): validated, the box's
// kept and delivered with the next robot pose, as over LCM.
class MocapIn {
 public:
  MocapIn(Endpoints& dds, const DdsConfig& c);
  // Takes what has arrived; fills part's mocap fields and calls events.OnMocap per robot pose.
  int Take(const MessageLimits& l, SensorSample* part, ControllerEvents& events);

 private:
  dds_entity_t box_reader_ = 0, pose_reader_ = 0;
  std::array<double, 3> box_{};
  bool have_box_ = false;
  std::string error_;
};

// The mocap poses out (the simulated robot's side): the box's first, then the robot's.
class MocapOut {
 public:
  MocapOut(Endpoints& dds, const DdsConfig& c);
  void Write(const SensorSample& s, bool box_valid);

 private:
  dds_entity_t box_writer_ = 0, pose_writer_ = 0;
};

// The operator's messages in: goals (PoseStamped on goal_topic, each valid one becomes
// events.OnGoal(x, y)) and commands (std_msgs/String on command_topic: events.OnOperator).
class OperatorIn {
 public:
  OperatorIn(Endpoints& dds, const DdsConfig& c);
  int Take(const MessageLimits& l, ControllerEvents& events);

 private:
  dds_entity_t goal_reader_ = 0, command_reader_ = 0;
  std::string error_;
};

// One operator command to command_topic: waits up to timeout_s for a matched reader, writes it
// and waits for the reader's acknowledgement. Throws IoError if no reader matched.
void WriteOperatorCommand(const DdsConfig& c, const std::string& name, double timeout_s);

// The estimated root pose out as tf2_msgs/TFMessage (world_frame -> base_frame).
class TfOut {
 public:
  TfOut(Endpoints& dds, const DdsConfig& c);
  void Write(const double* position, const double* quat, std::int64_t stamp_us);

 private:
  dds_entity_t writer_ = 0;
  std::string world_, base_;
};

// The plan's root path out as nav_msgs/Path (RootPaths sample 0, in world_frame), stamped with
// robot time, each pose a rollout step later.
class PathOut {
 public:
  PathOut(Endpoints& dds, const DdsConfig& c);
  void Write(const RootPaths& paths, std::int64_t stamp_us);

 private:
  dds_entity_t writer_ = 0;
  std::string world_;
  std::vector<geometry_msgs_msg_dds__PoseStamped_> poses_;
};

// One controller at a time: a command from another publisher is refused while the first is
// alive (it has written within the last half second of source time).
class OnePublisher {
 public:
  bool Refuses(const dds_sample_info_t& info) const {
    return publisher_ != 0 && info.publication_handle != publisher_ &&
           info.source_timestamp / 1000 - seen_us_ < 500000;
  }
  void Accepted(const dds_sample_info_t& info) {
    publisher_ = info.publication_handle;
    seen_us_ = info.source_timestamp / 1000;
  }

 private:
  dds_instance_handle_t publisher_ = 0;
  std::int64_t seen_us_ = 0;
};

}  // namespace wbmppi::dds
