cmake_minimum_required(VERSION 3.10)
project(mrs_msgs)

find_package(catkin REQUIRED COMPONENTS
  actionlib_msgs geometry_msgs message_generation std_msgs)

add_message_files(FILES
  ExecutorStatus.msg
  Propositions.msg
  SimEvent.msg
)
add_action_files(FILES
  Navigate.action
)
generate_messages(DEPENDENCIES actionlib_msgs geometry_msgs std_msgs)

catkin_package(CATKIN_DEPENDS actionlib_msgs geometry_msgs message_runtime std_msgs)
