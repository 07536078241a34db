// The ROS 1 transport of a build configured without roscpp: refused with what to install.
#include "wbmppi/bridge/ros1_transport.h"
#include "wbmppi/config/config_error.h"

namespace wbmppi {

namespace {
[[noreturn]] void Refuse() {
  throw ConfigError(
      "field 'bridge.transport': ros1, but this build has no ROS 1 (install ros-core-dev, "
      "libtf2-msgs-dev and python3-gencpp, e.g. scripts/setup.sh, and build again)");
}
}  // namespace

bool HaveRos1() { return false; }
std::unique_ptr<ControllerTransport> MakeRos1ControllerTransport(const BridgeConfig&,
                                                                 const mjModel*) {
  Refuse();
}
std::unique_ptr<RobotTransport> MakeRos1RobotTransport(const BridgeConfig&, const mjModel*) {
  Refuse();
}
void SendRos1OperatorCommand(const Ros1Config&, OperatorCommand, double) { Refuse(); }

}  // namespace wbmppi
