<?xml version="1.0"?>
<package format="3">
  <name>mrs_synthesis</name>
  <version>0.1.0</version>
  <description>Specification languages (.mrs, TLSF, slugsin), maps and regions, GR(1) games,
    the BDD solver, strategies, verification, diagnosis, exports and the `synthesize` CLI.
    Pure Python; no ROS runtime.</description>
  <maintainer email="dev@mrs.invalid">MRS developers</maintainer>
  <license>BSD-3-Clause</license>

  <buildtool_depend>catkin</buildtool_depend>
  <!-- Python packages. requirements.txt pins them into .venv; python3-dd-pip and
       python3-omega-pip are keys of rosdep/mrs.yaml (rosdistro has none for them). -->
  <exec_depend>python3-lark-parser</exec_depend>
  <exec_depend>python3-dd-pip</exec_depend>
  <exec_depend>python3-yaml</exec_depend>
  <exec_depend>python3-numpy</exec_depend>
  <exec_depend>python3-scipy</exec_depend>
  <exec_depend>python3-pil</exec_depend>
  <exec_depend>python3-matplotlib</exec_depend>
  <test_depend>python3-pytest</test_depend>
  <test_depend>python3-hypothesis</test_depend>
  <test_depend>python3-omega-pip</test_depend>
</package>
