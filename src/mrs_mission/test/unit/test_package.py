"""The package's structure: its core imports without ROS, its imports are declared."""


def test_core_imports_without_ros(package_checks):
    modules, rc, stderr = package_checks.ros_free("mrs_mission")
    assert "mrs_mission" in modules, modules
    assert rc == 0, stderr


def test_imports_are_declared_in_package_xml(package_checks):
    missing = package_checks.undeclared("mrs_mission")
    assert missing == {}, missing
