<?xml version="1.0"?>
<package format="3">
  <name>mrs_msgs</name>
  <version>0.1.0</version>
  <description>Messages, services and actions of the multi-robot controller-synthesis
    workspace: propositions, executor status, scenario events, and the navigation action.</description>
  <maintainer email="dev@mrs.invalid">MRS developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <build_depend>message_generation</build_depend>
  <depend>std_msgs</depend>
  <depend>geometry_msgs</depend>
  <depend>actionlib_msgs</depend>
  <exec_depend>message_runtime</exec_depend>
</package>
