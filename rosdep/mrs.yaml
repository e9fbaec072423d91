# rosdep keys of this workspace that rosdistro's database does not have (README,
# "Packaging"): the Python packages from PyPI that requirements.txt pins (`make setup`
# installs them into .venv). rosdistro has the others (python3-lark-parser, Debian's
# python3-lark; python3-pybullet-pip). Add it to rosdep's sources with
#   echo "yaml file://$PWD/rosdep/mrs.yaml" | sudo tee /etc/ros/rosdep/sources.list.d/10-mrs.list
#   rosdep update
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
