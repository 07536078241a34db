<?xml version="1.0"?>
<package format="2">
  <name>unitree_legged_msgs</name>
  <version>1.0.0</version>
  <description>The Unitree Go1 ROS 1 driver's low-level messages (unitree_legged_real's low_cmd and
    low_state), written field for field from their published definitions so that their MD5 sums
    match the driver's. Generated into C++ by gencpp when wbmppi builds.</description>
  <maintainer email="wbmppi@example.org">wbmppi</maintainer>
  <license>BSD</license>
  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <exec_depend>message_runtime</exec_depend>
</package>
