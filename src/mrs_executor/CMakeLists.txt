cmake_minimum_required(VERSION 3.10)
project(mrs_executor)

find_package(catkin REQUIRED COMPONENTS geometry_msgs mrs_msgs nav_msgs roscpp sensor_msgs
  std_msgs std_srvs tf2_msgs tf2_ros)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS geometry_msgs mrs_msgs nav_msgs roscpp sensor_msgs std_msgs
  std_srvs tf2_msgs tf2_ros)

# The C++ action handler (robot side of a service-bound action), see cpp/action_switch.cpp.
add_executable(action_switch cpp/action_switch.cpp)
target_include_directories(action_switch PRIVATE ${catkin_INCLUDE_DIRS})
target_link_libraries(action_switch ${catkin_LIBRARIES})
add_dependencies(action_switch ${catkin_EXPORTED_TARGETS})
install(TARGETS action_switch RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The C++ localizer (cpp/localizer_cpp.cpp) on the ROS-free particle filter (cpp/mcl),
# which is also a shared library of C functions, so that the unit tests hold it beside
# the Python filter (test/unit/test_mcl_cpp.py).
add_library(mrs_mcl SHARED cpp/mcl/mcl.cpp cpp/mcl/mcl_c.cpp)
target_compile_options(mrs_mcl PRIVATE -O2 -Wall -Wextra)
add_executable(localizer_cpp cpp/localizer_cpp.cpp)
target_compile_options(localizer_cpp PRIVATE -O2 -Wall -Wextra)
target_include_directories(localizer_cpp PRIVATE cpp ${catkin_INCLUDE_DIRS})
target_link_libraries(localizer_cpp mrs_mcl ${catkin_LIBRARIES})
add_dependencies(localizer_cpp ${catkin_EXPORTED_TARGETS})
install(TARGETS mrs_mcl LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})
install(TARGETS localizer_cpp RUNTIME DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The rosrun entry points (a few lines calling a module's main()), listed one by one so
# that catkin_lint sees each installed (test_catkin_lint.py: a node not listed fails it).
catkin_install_python(PROGRAMS
  nodes/executor
  nodes/localizer
  nodes/navigator
  nodes/robot
  nodes/scripted_props
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  set(_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml)
  # Unit tests: pytest, no roscore (catkin has no pytest macro; this is what it would do).
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${_xml}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
  # Integration tests: every test/rostest/*.test (rostest starts a master on a free port).
  find_package(rostest REQUIRED)
  file(GLOB _rostests CONFIGURE_DEPENDS RELATIVE ${PROJECT_SOURCE_DIR} test/rostest/*.test)
  foreach(_t ${_rostests})
    add_rostest(${_t})
  endforeach()
endif()
