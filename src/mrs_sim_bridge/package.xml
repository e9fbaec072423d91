<?xml version="1.0"?>
<package format="3">
  <name>mrs_sim_bridge</name>
  <version>0.1.0</version>
  <description>The simulated world: a PyBullet world built from a map_server map, robots
    with differential drive, laser and odometry, tf, simulated time, and scenario events
    and action effects; the sim_bridge node speaks the topics of a real robot base.</description>
  <maintainer email="dev@mrs.invalid">MRS developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>mrs_msgs</depend>
  <exec_depend>mrs_synthesis</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>tf2_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>python3-pybullet-pip</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pil</test_depend>
</package>
