cmake_minimum_required(VERSION 3.10)
project(mrs_msgs)

find_package(catkin REQUIRED COMPONENTS
  message_generation std_msgs geometry_msgs actionlib_msgs)

add_message_files(FILES
  Propositions.msg
  ExecutorStatus.msg
  SimEvent.msg
)
add_action_files(FILES
  Navigate.action
)
generate_messages(DEPENDENCIES std_msgs geometry_msgs actionlib_msgs)

catkin_package(CATKIN_DEPENDS message_runtime std_msgs geometry_msgs actionlib_msgs)
