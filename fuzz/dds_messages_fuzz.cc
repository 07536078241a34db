// libFuzzer target: Cyclone DDS's decoding of every message type wbmppi speaks (idl/*.idl: the
// checks a reader runs on a received sample, dds_stream_normalize_data, then dds_stream_read into
// the generated struct), and wbmppi's checks on what decodes: the Unitree command crc over the
// plain-C layout, the pose check, the status read back. The first byte picks the type; the rest
// is little-endian XCDR1, as Cyclone 0.10 sends final types. fuzz/README.md has the commands.
#include <dds/dds.h>
#include <dds/ddsi/ddsi_cdrstream.h>

#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <cstring>
#include <string>
#include <vector>

#include "dds_endpoints.h"
#include "ros2_msgs.h"
#include "unitree_go.h"
#include "unitree_hg.h"
#include "unitree_messages.h"

namespace {

const dds_topic_descriptor_t* const kTypes[] = {
    &unitree_go_msg_dds__LowState__desc,        &unitree_go_msg_dds__LowCmd__desc,
    &unitree_hg_msg_dds__LowState__desc,        &unitree_hg_msg_dds__LowCmd__desc,
    &geometry_msgs_msg_dds__PoseStamped__desc,  &diagnostic_msgs_msg_dds__DiagnosticArray__desc,
    &sensor_msgs_msg_dds__JointState__desc,     &sensor_msgs_msg_dds__Imu__desc,
    &std_msgs_msg_dds__Float64MultiArray__desc, &nav_msgs_msg_dds__Path__desc,
    &tf2_msgs_msg_dds__TFMessage__desc,
};
constexpr int kCount = sizeof(kTypes) / sizeof(kTypes[0]);

void Check(int which, const void* sample) {
  wbmppi::MessageLimits limits;
  switch (which) {
    case 1: {
      const auto& m = *static_cast<const unitree_go_msg_dds__LowCmd_*>(sample);
      (void)(wbmppi::CommandCrc(m) == m.crc);
      break;
    }
    case 3: {
      const auto& m = *static_cast<const unitree_hg_msg_dds__LowCmd_*>(sample);
      (void)(wbmppi::CommandCrc(m) == m.crc);
      break;
    }
    case 4:
      (void)wbmppi::dds::CheckPose(*static_cast<const geometry_msgs_msg_dds__PoseStamped_*>(sample),
                                   limits);
      break;
    case 5: {
      wbmppi::ControllerStatus s;
      (void)wbmppi::dds::ReadStatus(
          *static_cast<const diagnostic_msgs_msg_dds__DiagnosticArray_*>(sample), &s);
      break;
    }
    default:
      break;
  }
}

// Seeds: real samples of the fixed-size types, serialized as a writer would (XCDR1, little
// endian), written to $WBMPPI_FUZZ_SEEDS/dds-<type>.bin when that is set (fuzz/run.sh).
template <class T>
void WriteSeed(const char* dir, int which, T* sample) {
  dds_ostream_t os;
  dds_ostream_init(&os, 0, 1);
  dds_stream_write(&os, reinterpret_cast<const char*>(sample), kTypes[which]->m_ops);
  const std::string path = std::string(dir) + "/dds-" + std::to_string(which) + ".bin";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    const std::uint8_t tag = static_cast<std::uint8_t>(which);
    std::fwrite(&tag, 1, 1, f);
    std::fwrite(os.m_buffer, 1, os.m_index, f);
    std::fclose(f);
  }
  dds_ostream_fini(&os);
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("WBMPPI_FUZZ_SEEDS");
  if (!dir) return 0;
  unitree_go_msg_dds__LowState_ gs{};
  gs.head[0] = 0xFE, gs.head[1] = 0xEF, gs.level_flag = 0xFF, gs.imu_state.quaternion[0] = 1;
  WriteSeed(dir, 0, &gs);
  unitree_go_msg_dds__LowCmd_ gc{};
  gc.head[0] = 0xFE, gc.head[1] = 0xEF, gc.level_flag = 0xFF, gc.motor_cmd[0].mode = 1;
  gc.crc = wbmppi::CommandCrc(gc);
  WriteSeed(dir, 1, &gc);
  unitree_hg_msg_dds__LowState_ hs{};
  hs.imu_state.quaternion[0] = 1;
  WriteSeed(dir, 2, &hs);
  unitree_hg_msg_dds__LowCmd_ hc{};
  hc.crc = wbmppi::CommandCrc(hc);
  WriteSeed(dir, 3, &hc);
  char frame[] = "world";
  geometry_msgs_msg_dds__PoseStamped_ pose{};
  pose.header.frame_id = frame;
  pose.pose.orientation.w = 1;
  WriteSeed(dir, 4, &pose);
  sensor_msgs_msg_dds__Imu_ imu{};
  imu.header.frame_id = frame;
  imu.orientation.w = 1;
  WriteSeed(dir, 7, &imu);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1 || size > (1u << 20)) return 0;
  const int which = data[0] % kCount;
  const dds_topic_descriptor_t* type = kTypes[which];
  std::vector<char> buffer(data + 1, data + size);  // normalize works in place
  const auto n = static_cast<std::uint32_t>(buffer.size());
  std::uint32_t offset = 0;
  if (n == 0 || !dds_stream_normalize_data(buffer.data(), &offset, n, false, 1, type->m_ops))
    return 0;
  void* sample = std::calloc(1, type->m_size);
  dds_istream_t is;
  dds_istream_init(&is, n, buffer.data(), 1);
  dds_stream_read(&is, static_cast<char*>(sample), type->m_ops);
  Check(which, sample);
  dds_stream_free_sample(sample, type->m_ops);
  std::free(sample);
  return 0;
}
