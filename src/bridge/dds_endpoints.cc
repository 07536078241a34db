#include "dds_endpoints.h"

#include <cctype>
#include <chrono>
#include <cstdlib>
#include <map>
#include <mutex>
#include <thread>
#include <utility>
#include <vector>

#include "status_fields.h"
#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi::dds {

namespace {

// Domains created with an interface setting, shared by the transports of one process.
std::mutex g_domains_mutex;
std::map<int, std::pair<dds_entity_t, int>> g_domains;  // id -> (domain, users)

std::string Error(const char* what, dds_return_t rc) {
  return std::string("bridge.dds: ") + what + ": " + dds_strretcode(rc);
}

}  // namespace

Participant::Participant(const DdsConfig& c) : domain_id_(c.domain_id) {
  if (!c.interface.empty()) {
    for (char ch : c.interface)
      if (!(std::isalnum(static_cast<unsigned char>(ch)) || ch == '.' || ch == '-' || ch == '_'))
        throw ConfigError("field 'bridge.dds.interface': '" + c.interface +
                          "' is not an interface name");
    std::lock_guard<std::mutex> lock(g_domains_mutex);
    auto it = g_domains.find(domain_id_);
    if (it == g_domains.end()) {
      const std::string xml =
          "<CycloneDDS><Domain Id=\"any\"><General><Interfaces><NetworkInterface name=\"" +
          c.interface + "\"/></Interfaces></General></Domain></CycloneDDS>";
      const dds_entity_t d =
          dds_create_domain(static_cast<dds_domainid_t>(domain_id_), xml.c_str());
      if (d < 0) throw IoError(Error(("cannot use interface '" + c.interface + "'").c_str(), d));
      it = g_domains.emplace(domain_id_, std::make_pair(d, 0)).first;
    }
    ++it->second.second;
    shared_domain_ = true;
  }
  participant_ = dds_create_participant(static_cast<dds_domainid_t>(domain_id_), nullptr, nullptr);
  if (participant_ < 0) {
    Release();
    throw IoError(Error("cannot create a participant", participant_));
  }
}

Participant::~Participant() {
  dds_delete(participant_);
  Release();
}

void Participant::Release() {
  if (!shared_domain_) return;
  std::lock_guard<std::mutex> lock(g_domains_mutex);
  auto it = g_domains.find(domain_id_);
  if (it != g_domains.end() && --it->second.second == 0) {
    dds_delete(it->second.first);
    g_domains.erase(it);
  }
  shared_domain_ = false;
}

Endpoints::Endpoints(const DdsConfig& c) : participant_(c), qos_(dds_create_qos()) {
  dds_qset_reliability(qos_, c.reliable ? DDS_RELIABILITY_RELIABLE : DDS_RELIABILITY_BEST_EFFORT,
                       DDS_MSECS(100));
  dds_qset_history(qos_, DDS_HISTORY_KEEP_LAST, c.history_depth);
  dds_qset_durability(qos_, DDS_DURABILITY_VOLATILE);
  waitset_ = dds_create_waitset(participant_.get());
  if (waitset_ < 0) throw IoError(Error("cannot create a waitset", waitset_));
}

Endpoints::~Endpoints() { dds_delete_qos(qos_); }

dds_entity_t Endpoints::Topic(const dds_topic_descriptor_t* type, const std::string& name) {
  const dds_entity_t t = dds_create_topic(participant_.get(), type, name.c_str(), nullptr, nullptr);
  if (t < 0) throw IoError(Error(("cannot create topic " + name).c_str(), t));
  return t;
}

dds_entity_t Endpoints::Writer(dds_entity_t topic) {
  const dds_entity_t w = dds_create_writer(participant_.get(), topic, qos_, nullptr);
  if (w < 0) throw IoError(Error("cannot create a writer", w));
  return w;
}

dds_entity_t Endpoints::Reader(dds_entity_t topic) {
  const dds_entity_t r = dds_create_reader(participant_.get(), topic, qos_, nullptr);
  if (r < 0) throw IoError(Error("cannot create a reader", r));
  const dds_entity_t cond = dds_create_readcondition(r, DDS_ANY_STATE);
  if (cond < 0 || dds_waitset_attach(waitset_, cond, r) < 0)
    throw IoError(Error("cannot wait on a reader", cond));
  return r;
}

void Endpoints::Wait(double timeout_s) {
  if (timeout_s <= 0) return;
  dds_waitset_wait(waitset_, nullptr, 0, static_cast<dds_duration_t>(timeout_s * 1e9));
}

void CheckTopic(const std::string& name, const char* field) {
  if (name.empty() || name.find_first_of(" \t\n#*?") != std::string::npos)
    throw ConfigError(std::string("field 'bridge.dds.") + field + "': '" + name +
                      "' is not a DDS topic name (e.g. rt/lowcmd)");
}

std::int64_t StampOf(const builtin_interfaces_msg_dds__Time_& t) {
  return std::int64_t(t.sec) * 1000000 + std::int64_t(t.nanosec / 1000);
}

builtin_interfaces_msg_dds__Time_ TimeOf(std::int64_t stamp_us) {
  builtin_interfaces_msg_dds__Time_ t;
  t.sec = static_cast<std::int32_t>(stamp_us / 1000000);
  t.nanosec = static_cast<std::uint32_t>((stamp_us % 1000000) * 1000);
  return t;
}

const char* CheckPose(const geometry_msgs_msg_dds__PoseStamped_& m, const MessageLimits& l) {
  const double p[3] = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
  if (!AllWithin(p, 3, -l.position_max, l.position_max)) return "pose.position";
  const double q[4] = {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y,
                       m.pose.orientation.z};
  if (!UnitQuat(q, l.quat_norm_tolerance)) return "pose.orientation";
  return nullptr;
}

void WriteStatus(dds_entity_t writer, const ControllerStatus& s) {
  // Not the hot path (status_rate_hz, and on a change): plain strings.
  auto fields = StatusFields(s);
  std::vector<diagnostic_msgs_msg_dds__KeyValue_> kv;
  for (auto& [key, value] : fields) kv.push_back({key.data(), value.data()});
  std::string reason = s.reason;
  char name[] = "wbmppi/controller", hw[] = "wbmppi", frame[] = "";
  diagnostic_msgs_msg_dds__DiagnosticStatus_ status{};
  status.level = s.mode == 0 ? 0 : (s.mode == 1 ? 1 : 2);  // running OK, damping WARN, else ERROR
  status.name = name;
  status.message = reason.data();
  status.hardware_id = hw;
  status.values._maximum = status.values._length = static_cast<std::uint32_t>(kv.size());
  status.values._buffer = kv.data();
  status.values._release = false;
  diagnostic_msgs_msg_dds__DiagnosticArray_ array{};
  array.header.stamp = TimeOf(s.timestamp_us);
  array.header.frame_id = frame;
  array.status._maximum = array.status._length = 1;
  array.status._buffer = &status;
  array.status._release = false;
  dds_write(writer, &array);
}

bool ReadStatus(const diagnostic_msgs_msg_dds__DiagnosticArray_& m, ControllerStatus* s) {
  StatusFieldReader reader(s);
  if (m.status._length < 1) return false;
  const auto& st = m.status._buffer[0];
  s->reason = st.message ? st.message : "";
  for (std::uint32_t k = 0; k < st.values._length; ++k)
    reader.Field(st.values._buffer[k].key ? st.values._buffer[k].key : "",
                 st.values._buffer[k].value ? st.values._buffer[k].value : "");
  reader.Finish();
  return true;
}

MocapIn::MocapIn(Endpoints& dds, const DdsConfig& c) {
  box_reader_ = dds.Reader(dds.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.box_topic));
  pose_reader_ = dds.Reader(dds.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.mocap_topic));
}

int MocapIn::Take(const MessageLimits& l, SensorSample* part, ControllerEvents& events) {
  auto reject = [&](const char* what, const char* field) {
    error_ = std::string(what) + field;
    events.OnRejected(StateChannel::kMocap, error_.c_str());
  };
  int n = TakeAll<geometry_msgs_msg_dds__PoseStamped_>(
      box_reader_, [&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
        if (const char* bad = CheckPose(m, l)) return reject("box.", bad);
        box_ = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
        have_box_ = true;
      });
  n += TakeAll<geometry_msgs_msg_dds__PoseStamped_>(
      pose_reader_, [&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
        if (const char* bad = CheckPose(m, l)) return reject("mocap.", bad);
        part->mocap = true;
        part->mocap_position = {m.pose.position.x, m.pose.position.y, m.pose.position.z};
        part->mocap_quat = {m.pose.orientation.w, m.pose.orientation.x, m.pose.orientation.y,
                            m.pose.orientation.z};
        part->box_position = box_;
        events.OnMocap(*part, have_box_, StampOf(m.header.stamp));
      });
  return n;
}

MocapOut::MocapOut(Endpoints& dds, const DdsConfig& c) {
  box_writer_ = dds.Writer(dds.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.box_topic));
  pose_writer_ = dds.Writer(dds.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.mocap_topic));
}

void MocapOut::Write(const SensorSample& s, bool box_valid) {
  char frame[] = "world";
  geometry_msgs_msg_dds__PoseStamped_ p{};
  p.header.stamp = TimeOf(ToMicros(s.time));
  p.header.frame_id = frame;
  if (box_valid) {
    p.pose.position = {s.box_position[0], s.box_position[1], s.box_position[2]};
    p.pose.orientation = {0, 0, 0, 1};
    dds_write(box_writer_, &p);
  }
  p.pose.position = {s.mocap_position[0], s.mocap_position[1], s.mocap_position[2]};
  p.pose.orientation = {s.mocap_quat[1], s.mocap_quat[2], s.mocap_quat[3], s.mocap_quat[0]};
  dds_write(pose_writer_, &p);
}

OperatorIn::OperatorIn(Endpoints& dds, const DdsConfig& c) {
  goal_reader_ = dds.Reader(dds.Topic(&geometry_msgs_msg_dds__PoseStamped__desc, c.goal_topic));
  command_reader_ = dds.Reader(dds.Topic(&std_msgs_msg_dds__String__desc, c.command_topic));
}

int OperatorIn::Take(const MessageLimits& l, ControllerEvents& events) {
  int n = TakeAll<geometry_msgs_msg_dds__PoseStamped_>(
      goal_reader_, [&](const geometry_msgs_msg_dds__PoseStamped_& m, const dds_sample_info_t&) {
        if (const char* bad = CheckPose(m, l)) {
          error_ = std::string("goal.") + bad;
          return events.OnRejected(StateChannel::kOperator, error_.c_str());
        }
        events.OnGoal(m.pose.position.x, m.pose.position.y);
      });
  n += TakeAll<std_msgs_msg_dds__String_>(
      command_reader_, [&](const std_msgs_msg_dds__String_& m, const dds_sample_info_t&) {
        OperatorCommand command;
        if (!m.data || !ParseOperatorCommand(m.data, &command))
          return events.OnRejected(StateChannel::kOperator,
                                   "command.data (not one of damp, stop, resume)");
        events.OnOperator(command);
      });
  return n;
}

void WriteOperatorCommand(const DdsConfig& c, const std::string& name, double timeout_s) {
  CheckTopic(c.command_topic, "command_topic");
  Endpoints dds(c);
  const dds_entity_t writer =
      dds.Writer(dds.Topic(&std_msgs_msg_dds__String__desc, c.command_topic));
  const auto end = std::chrono::steady_clock::now() + std::chrono::duration<double>(timeout_s);
  dds_publication_matched_status_t matched{};
  while (dds_get_publication_matched_status(writer, &matched) == DDS_RETCODE_OK &&
         matched.current_count == 0) {
    if (std::chrono::steady_clock::now() > end)
      throw IoError("DDS: no controller reads " + c.command_topic + " on domain " +
                    std::to_string(c.domain_id) + " within " + std::to_string(timeout_s) + " s");
    std::this_thread::sleep_for(std::chrono::milliseconds(20));
  }
  std::string data = name;
  std_msgs_msg_dds__String_ m{data.data()};
  dds_write(writer, &m);
  dds_wait_for_acks(writer, DDS_SECS(2));
}

TfOut::TfOut(Endpoints& dds, const DdsConfig& c) : world_(c.world_frame), base_(c.base_frame) {
  writer_ = dds.Writer(dds.Topic(&tf2_msgs_msg_dds__TFMessage__desc, c.tf_topic));
}

void TfOut::Write(const double* position, const double* quat, std::int64_t stamp_us) {
  geometry_msgs_msg_dds__TransformStamped_ t{};
  t.header.stamp = TimeOf(stamp_us);
  t.header.frame_id = world_.data();
  t.child_frame_id = base_.data();
  t.transform.translation = {position[0], position[1], position[2]};
  t.transform.rotation = {quat[1], quat[2], quat[3], quat[0]};
  tf2_msgs_msg_dds__TFMessage_ m{};
  m.transforms._maximum = m.transforms._length = 1;
  m.transforms._buffer = &t;
  m.transforms._release = false;
  dds_write(writer_, &m);
}

PathOut::PathOut(Endpoints& dds, const DdsConfig& c) : world_(c.world_frame) {
  writer_ = dds.Writer(dds.Topic(&nav_msgs_msg_dds__Path__desc, c.plan_topic));
}

void PathOut::Write(const RootPaths& r, std::int64_t stamp_us) {
  if (r.samples <= 0) return;
  poses_.resize(r.points);  // allocates once: the shape never changes
  for (int i = 0; i < r.points; ++i) {
    geometry_msgs_msg_dds__PoseStamped_& p = poses_[i];
    p.header.stamp = TimeOf(stamp_us + ToMicros(i * r.stride * r.dt));
    p.header.frame_id = world_.data();
    p.pose.position = {r.path(0)[3 * i], r.path(0)[3 * i + 1], r.path(0)[3 * i + 2]};
    p.pose.orientation = {0, 0, 0, 1};
  }
  nav_msgs_msg_dds__Path_ m{};
  m.header.stamp = TimeOf(stamp_us);
  m.header.frame_id = world_.data();
  m.poses._maximum = m.poses._length = static_cast<std::uint32_t>(r.points);
  m.poses._buffer = poses_.data();
  m.poses._release = false;
  dds_write(writer_, &m);
}

}  // namespace wbmppi::dds
