cmake_minimum_required(VERSION 3.10)
project(mrs_sim_bridge)

find_package(catkin REQUIRED COMPONENTS mrs_msgs)
catkin_python_setup()
catkin_package(CATKIN_DEPENDS mrs_msgs)

# The laser's ray caster (cpp/raycast.cpp), a shared library of C functions that
# mrs_sim_bridge.raycast loads through ctypes.
add_library(mrs_raycast SHARED cpp/raycast.cpp)
target_include_directories(mrs_raycast PRIVATE ${catkin_INCLUDE_DIRS})
target_compile_options(mrs_raycast PRIVATE -O2 -Wall -Wextra)
install(TARGETS mrs_raycast LIBRARY DESTINATION ${CATKIN_PACKAGE_LIB_DESTINATION})

# The rosrun entry points (a few lines calling a module's main()), listed one by one so
# that catkin_lint sees each installed.
catkin_install_python(PROGRAMS
  nodes/check_scenario
  nodes/sim_bridge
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
