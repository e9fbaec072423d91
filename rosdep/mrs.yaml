# rosdep keys of this workspace that rosdistro's database does not have: the Python
# packages from PyPI that requirements.txt pins (and `make setup` installs into .venv).
# rosdistro has python3-lark-parser (Debian's python3-lark) and python3-pybullet-pip; these
# two are ours. Use them with
#   echo "yaml file://$PWD/rosdep/mrs.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/50-mrs.list
#   rosdep update
# (README, "Packaging").
python3-dd-pip:
  debian:
    pip:
      packages: [dd]
  ubuntu:
    pip:
      packages: [dd]
python3-omega-pip:
  debian:
    pip:
      packages: [omega]
  ubuntu:
    pip:
      packages: [omega]
