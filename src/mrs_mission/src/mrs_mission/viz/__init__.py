"""What rviz shows of a mission, without ROS: the markers of regions, robot states and
events (`markers`), a URDF per robot (`urdf`), the `.rviz` configuration (`rviz_config`)
and the reading of rviz screenshots the tests use (`screen`). The node `mission_viz`
(`mrs_mission.ros_viz`) converts the markers to visualization_msgs/MarkerArray."""
