cmake_minimum_required(VERSION 3.10)
project(mrs_synthesis)

find_package(catkin REQUIRED)
catkin_python_setup()
catkin_package()

catkin_install_python(PROGRAMS scripts/synthesize
  DESTINATION ${CATKIN_PACKAGE_BIN_DESTINATION})

# The workspace's maps and specifications, so that $(rospack find mrs_synthesis)/maps/...
# and .../specs/... work in the devel space (maps and specs here are symlinks to the
# repository's maps/ and specs/) and after `catkin_make install` (copies). The specs name
# their maps relative to themselves (../maps/home.yaml), which holds in both.
# ("maps/." and not "maps/": install(DIRECTORY) would copy the symlink itself.)
install(DIRECTORY maps/. DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/maps
  PATTERN "generate.py" EXCLUDE)
install(DIRECTORY specs/. DESTINATION ${CATKIN_PACKAGE_SHARE_DESTINATION}/specs)

if(CATKIN_ENABLE_TESTING)
  # Unit tests: pytest, no roscore (catkin has no pytest macro; this is what it would do),
  # on two workers (pytest-xdist): nothing else runs while they do, and they assert no times.
  set(_xml ${CATKIN_TEST_RESULTS_DIR}/${PROJECT_NAME}/pytest-unit.xml)
  catkin_run_tests_target(pytest unit pytest-unit.xml
    COMMAND "${PYTHON_EXECUTABLE} -m pytest -q -n 2 ${PROJECT_SOURCE_DIR}/test/unit --junitxml=${_xml}"
    WORKING_DIRECTORY ${PROJECT_SOURCE_DIR})
endif()
