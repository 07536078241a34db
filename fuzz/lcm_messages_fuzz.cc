// libFuzzer target: every LCM message decoder (lcm-gen's decode for the six types in lcm/) and
// wbmppi's validation of what decodes (bridge/messages.h), on arbitrary bytes. The first byte picks
// the type. fuzz/README.md has the build and run commands.
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <stdexcept>
#include <string>

#include "controller_command_lcmt.hpp"
#include "controller_status_lcmt.hpp"
#include "leg_control_data_lcmt.hpp"
#include "mocap_pose_lcmt.hpp"
#include "pd_tau_targets_lcmt.hpp"
#include "state_estimator_lcmt.hpp"
#include "wbmppi/bridge/lcm_transport.h"
#include "wbmppi/bridge/messages.h"

namespace {

template <class T>
void Decode(const std::uint8_t* data, std::size_t size, bool check) {
  T m;
  if (m.decode(data, 0, static_cast<int>(size)) < 0) return;
  if (check) {
    wbmppi::MessageLimits limits;
    limits.q_lo.fill(-3.2);
    limits.q_hi.fill(3.2);
    if constexpr (requires { wbmppi::Check(m, limits); }) (void)wbmppi::Check(m, limits);
  }
  // What decoded encodes back to a message of the same size.
  std::uint8_t out[4096];
  const int n = m.getEncodedSize();
  if (n > 0 && n <= static_cast<int>(sizeof(out))) (void)m.encode(out, 0, n);
}

// Seeds: one encoded message of each type, written to $WBMPPI_FUZZ_SEEDS/lcm-<type>.bin when
// that is set (fuzz/run.sh).
template <class T>
void WriteSeed(const char* dir, int which, const T& m) {
  std::uint8_t out[4096];
  out[0] = static_cast<std::uint8_t>(which);
  const int n = m.getEncodedSize();
  if (n <= 0 || n >= static_cast<int>(sizeof(out)) || m.encode(out, 1, n) < 0) return;
  const std::string path = std::string(dir) + "/lcm-" + std::to_string(which) + ".bin";
  if (FILE* f = std::fopen(path.c_str(), "wb")) {
    std::fwrite(out, 1, static_cast<std::size_t>(n) + 1, f);
    std::fclose(f);
  }
}

}  // namespace

extern "C" int LLVMFuzzerInitialize(int*, char***) {
  const char* dir = std::getenv("WBMPPI_FUZZ_SEEDS");
  if (!dir) return 0;
  WriteSeed(dir, 0, pd_tau_targets_lcmt{});
  WriteSeed(dir, 1, leg_control_data_lcmt{});
  state_estimator_lcmt e{};
  e.quat[0] = 1;
  WriteSeed(dir, 2, e);
  mocap_pose_lcmt p{};
  p.quat[0] = 1;
  WriteSeed(dir, 3, p);
  controller_command_lcmt c{};
  c.command = 1;
  WriteSeed(dir, 4, c);
  controller_status_lcmt s{};
  s.reason = "running";
  s.last_error = "";
  WriteSeed(dir, 5, s);
  return 0;
}

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  if (size < 1) return 0;
  const std::uint8_t which = data[0] % 6;
  ++data, --size;
  switch (which) {
    case 0:
      Decode<pd_tau_targets_lcmt>(data, size, true);
      break;
    case 1:
      Decode<leg_control_data_lcmt>(data, size, true);
      break;
    case 2:
      Decode<state_estimator_lcmt>(data, size, true);
      break;
    case 3:
      Decode<mocap_pose_lcmt>(data, size, true);
      break;
    case 4: {
      controller_command_lcmt m;
      if (m.decode(data, 0, static_cast<int>(size)) >= 0) (void)wbmppi::Check(m);
      break;
    }
    default:
      // lcm-gen's string decoding overflows and throws on a negative length: decoded only after
      // the robot transport's own check of the lengths (LcmRobotTransport::OnStatus).
      if (wbmppi::StatusStringsFit(data, static_cast<std::int64_t>(size)))
        Decode<controller_status_lcmt>(data, size, false);
      break;
  }
  return 0;
}
