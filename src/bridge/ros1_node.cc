#include "ros1_node.h"

#include <ros/master.h>
#include <ros/names.h>

#include <chrono>
#include <map>
#include <thread>

#include "wbmppi/config/config_error.h"
#include "wbmppi/config/io_error.h"

namespace wbmppi::ros1 {

void CheckTopic(const std::string& name, const char* field) {
  std::string error;
  if (name.empty() || !ros::names::validate(name, error))
    throw ConfigError(std::string("field 'bridge.ros1.") + field + "': '" + name +
                      "' is no ROS name" + (error.empty() ? "" : " (" + error + ")"));
}

Node::Node(const Ros1Config& c, const std::string& name)
    : queue_size_(c.queue_size), tcp_nodelay_(c.tcp_nodelay) {
  if (!ros::isInitialized()) {
    std::string error;
    if (name.empty() || name.find('/') != std::string::npos || !ros::names::validate(name, error))
      throw ConfigError("field 'bridge.ros1': node name '" + name + "' is no ROS base name");
    std::map<std::string, std::string> remappings;
    if (!c.master_uri.empty()) remappings["__master"] = c.master_uri;
    // The process's own signal handling stays (wbmppi stops cleanly on SIGINT / SIGTERM).
    ros::init(remappings, name, ros::init_options::NoSigintHandler);
  }
  // Without a master, roscpp would retry forever on the first advertise: ask first.
  const auto end =
      std::chrono::steady_clock::now() + std::chrono::duration<double>(c.master_timeout_s);
  while (!ros::master::check()) {
    if (std::chrono::steady_clock::now() > end)
      throw IoError("ROS 1: no master at " + ros::master::getURI() + " within " +
                    std::to_string(c.master_timeout_s) +
                    " s (start roscore, or set ROS_MASTER_URI / bridge.ros1.master_uri)");
    std::this_thread::sleep_for(std::chrono::milliseconds(100));
  }
  handle_ = std::make_unique<ros::NodeHandle>();
  handle_->setCallbackQueue(&queue_);
}

Node::~Node() {
  handle_.reset();  // the last NodeHandle shuts the node down
  queue_.clear();
}

ros::TransportHints Node::hints() const {
  return tcp_nodelay_ ? ros::TransportHints().tcpNoDelay() : ros::TransportHints();
}

void Node::Poll(double timeout_s) {
  queue_.callAvailable(ros::WallDuration(timeout_s > 0 ? timeout_s : 0.0));
}

}  // namespace wbmppi::ros1
