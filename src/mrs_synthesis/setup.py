"""The package layout and version, for both builds of mrs_synthesis.

catkin_python_setup() reads this file's setup() arguments (it needs `version`, `packages`
and `package_dir`) for the devel space and runs it to install; pip builds the wheel from
pyproject.toml, which has the rest of the metadata, and this file. The version is
package.xml's (catkin checks that they agree), read without catkin_pkg, so that pip needs
no ROS. docs/packaging.md.
"""

import os
import xml.etree.ElementTree as ET

from setuptools import find_packages, setup

HERE = os.path.dirname(os.path.abspath(__file__))


PACKAGE_XML = ET.parse(os.path.join(HERE, "package.xml")).getroot()


setup(
    version=PACKAGE_XML.findtext("version").strip(),
    license=PACKAGE_XML.findtext("license").strip(),
    packages=find_packages("src"),
    package_dir={"": "src"},
    package_data={"": ["*.lark", "py.typed"]},
)
