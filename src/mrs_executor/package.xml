<?xml version="1.0"?>
<package format="3">
  <name>mrs_executor</name>
  <version>0.1.0</version>
  <description>Runs synthesized automata on robots: the executor (the paper's Algorithms 1
    and 2), navigation (grid planner, path follower, particle-filter localizer), and their
    nodes. It needs no simulator: mrs_mission runs it with one.</description>
  <maintainer email="dev@mrs.invalid">MRS developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>mrs_msgs</depend>
  <depend>roscpp</depend>
  <exec_depend>mrs_synthesis</exec_depend>
  <exec_depend>rospy</exec_depend>
  <depend>std_msgs</depend>
  <depend>std_srvs</depend>
  <depend>geometry_msgs</depend>
  <depend>nav_msgs</depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <depend>sensor_msgs</depend>
  <depend>tf2_ros</depend>
  <depend>tf2_msgs</depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>rosgraph</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-psutil</test_depend>
  <test_depend>python3-pil</test_depend>
</package>
