cmake_minimum_required(VERSION 3.10)
project(mrs_synthesis)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/synthesize
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

if(CATKIN_ENABLE_TESTING)
  # Unit tests: pytest, no roscore (catkin has no pytest macro; this is what it would do).
  set(_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml)
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${_xml}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
