# The ROS packages the package.xml files name, as Debian bookworm packages them (README,
# "Packaging"). rosdistro's noetic rules name only Ubuntu's ros-noetic-* packages, so on
# Debian `rosdep check` fails for every ROS key ("No definition of [rospy] for OS
# [debian]"); with this file listed first it resolves them to these packages (what
# tools/setup.sh installs). Only for rosdep check/install on Debian: with it, rosdep no
# longer knows these keys as ROS packages, and catkin_lint then reports them as system
# dependencies in CATKIN_DEPENDS. Use it with
#   echo "yaml file://$PWD/rosdep/debian-ros.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/09-mrs-debian.list
actionlib:
  debian:
    bookworm: [python3-actionlib, libactionlib-dev]
actionlib_msgs:
  debian:
    bookworm: [python3-actionlib-msgs, libactionlib-msgs-dev]
catkin:
  debian:
    bookworm: [catkin]
geometry_msgs:
  debian:
    bookworm: [python3-geometry-msgs, libgeometry-msgs-dev]
message_generation:
  debian:
    bookworm: [ros-message-generation]
message_runtime:
  debian:
    bookworm: [ros-message-runtime]
move_base_msgs:
  debian:
    bookworm: [python3-move-base-msgs, libmove-base-msgs-dev]
nav_msgs:
  debian:
    bookworm: [python3-nav-msgs]
robot_state_publisher:
  debian:
    bookworm: [ros-robot-state-publisher]
rosbag:
  debian:
    bookworm: [python3-rosbag]
rosbag_storage:
  debian:
    bookworm: [librosbag-storage-dev]
roscpp:
  debian:
    bookworm: [libroscpp-dev]
rosgraph:
  debian:
    bookworm: [python3-rosgraph]
rosgraph_msgs:
  debian:
    bookworm: [python3-rosgraph-msgs]
rospy:
  debian:
    bookworm: [python3-rospy]
rostest:
  debian:
    bookworm: [python3-rostest]
rviz:
  debian:
    bookworm: [rviz]
sensor_msgs:
  debian:
    bookworm: [python3-sensor-msgs]
std_msgs:
  debian:
    bookworm: [python3-std-msgs, libstd-msgs-dev]
std_srvs:
  debian:
    bookworm: [python3-std-srvs, libstd-srvs-dev]
tf2_msgs:
  debian:
    bookworm: [python3-tf2-msgs]
tf2_ros:
  debian:
    bookworm: [python3-tf2-ros, libtf2-ros-dev]
topic_tools:
  debian:
    bookworm: [libtopic-tools-dev]
visualization_msgs:
  debian:
    bookworm: [python3-visualization-msgs]
