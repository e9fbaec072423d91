cmake_minimum_required(VERSION 3.10)
project(mrs_mission)

find_package(catkin REQUIRED COMPONENTS rosbag_storage roscpp topic_tools)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS rosbag_storage roscpp topic_tools)

# The mission's recorder (cpp/record.cpp): rosbag record's bag, on one thread.
add_executable(record cpp/record.cpp)
target_compile_options(record PRIVATE -O2 -Wall -Wextra)
target_include_directories(record PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(record ${catkin_LIBRARIES})
install(TARGETS record RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# LD_PRELOAD library that makes roscpp's XML-RPC server bind MRS_BIND_ADDRESS instead of
# every address (see cpp/bind_address.c); the mission runner preloads it.
add_library(mrs_bind SHARED cpp/bind_address.c)
target_link_libraries(mrs_bind ${CMAKE_DL_LIBS})
install(TARGETS mrs_bind LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# The rosrun entry points (a few lines calling a module's main()), listed one by one so
# that catkin_lint sees each installed (test_catkin_lint.py: a node not listed fails it).
catkin_install_python(PROGRAMS
  nodes/mission_report
  nodes/mission_viz
  nodes/run_mission
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})
# The .rviz configuration of the home-service mission (rviz -d $(rospack find ...)/rviz/...).
install(DIRECTORY rviz DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  set(_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml)
  # Unit tests: pytest, no roscore (catkin has no pytest macro; this is what it would do),
  # on two workers (pytest-xdist): nothing else runs while they do, and they assert no times.
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -n 2 ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${_xml}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Integration tests: every test/rostest/*.test (rostest starts a master on a free port).
  find_package(rostest REQUIRED)
  file(GLOB _rostests CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(_t ${_rostests})
    add_rostest(${_t})
  endforeach()
endif()
