<?xml version="1.0"?>
<package format="3">
  <name>mrs_mission</name>
  <version>0.1.0</version>
  <description>The mission of a whole team: its runner (synthesis, the team check, every node of
    every robot, the simulator and the recorder, on one host or several), the mission report
    with its ground-truth check of the guarantees, and the rviz view (markers, URDF, config).
    It sits above mrs_executor and mrs_sim_bridge.</description>
  <maintainer email="dev@mrs.invalid">MRS developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <depend>roscpp</depend>
  <depend>rosbag_storage</depend>
  <depend>topic_tools</depend>
  <exec_depend>mrs_msgs</exec_depend>
  <exec_depend>mrs_synthesis</exec_depend>
  <exec_depend>mrs_executor</exec_depend>
  <exec_depend>mrs_sim_bridge</exec_depend>
  <exec_depend>rospy</exec_depend>
  <exec_depend>rosgraph</exec_depend>
  <exec_depend>rosbag</exec_depend>
  <exec_depend>geometry_msgs</exec_depend>
  <exec_depend>nav_msgs</exec_depend>
  <exec_depend>rosgraph_msgs</exec_depend>
  <exec_depend>sensor_msgs</exec_depend>
  <exec_depend>std_msgs</exec_depend>
  <exec_depend>tf2_ros</exec_depend>
  <exec_depend>actionlib</exec_depend>
  <exec_depend>actionlib_msgs</exec_depend>
  <exec_depend>move_base_msgs</exec_depend>
  <exec_depend>visualization_msgs</exec_depend>
  <exec_depend>robot_state_publisher</exec_depend>
  <exec_depend>rviz</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <exec_depend>python3-psutil</exec_depend>
  <test_depend>rostest</test_depend>
  <test_depend>std_srvs</test_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-pil</test_depend>
</package>
