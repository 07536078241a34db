#pragma once
// The process's ROS 1 node and what every ROS 1 profile shares: a NodeHandle on its own callback
// queue (run by the transport's Poll, on the caller's thread), topic name checks and the
// subscriber options of bridge.ros1. Private to the bridge.

#include <ros/callback_queue.h>
#include <ros/ros.h>

#include <memory>
#include <string>

#include "wbmppi/bridge/bridge_config.h"

namespace wbmppi::ros1 {

class Node {
 public:
  // Initialises ROS under `name` (once per process: a second end in the same process joins the
  // first's node), waits up to master_timeout_s for the master. Throws IoError without a master,
  // ConfigError for a bad name.
  Node(const Ros1Config& c, const std::string& name);
  ~Node();
  Node(const Node&) = delete;
  Node& operator=(const Node&) = delete;

  ros::NodeHandle& handle() { return *handle_; }
  int queue_size() const { return queue_size_; }
  ros::TransportHints hints() const;
  // Runs the callbacks that have arrived, waiting up to timeout_s [s] for the first.
  void Poll(double timeout_s);

 private:
  ros::CallbackQueue queue_;
  std::unique_ptr<ros::NodeHandle> handle_;
  int queue_size_ = 10;
  bool tcp_nodelay_ = true;
};

// ConfigError unless `name` is a valid ROS graph name; `field` names the bridge.ros1 field.
void CheckTopic(const std::string& name, const char* field);

}  // namespace wbmppi::ros1
