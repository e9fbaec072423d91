#!/usr/bin/env bash
# Set up the workspace on a Debian bookworm machine, skipping whatever is already done:
#   1. the Debian packages (ROS 1 from Debian, build tools), installed only when missing;
#   2. the virtual environment .venv (from /usr/bin/python3 with the system site packages,
#      so it sees the Debian ROS packages), with requirements.txt installed into it;
#   3. catkin_make with that environment's Python.
# Used by `make setup`, which `make test` and `make demo` call first.
set -euo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"

debs=(
  build-essential cmake python3-venv python3-dev graphviz
  catkin ros-core-dev rosbash librosbag-storage-dev libtopic-tools-dev
  python3-rospy python3-rosbag python3-rostest python3-roslaunch python3-rosnode
  python3-rostopic python3-rosservice python3-rosparam python3-rosmsg
  python3-tf2-ros python3-tf2-msgs libtf2-ros-dev
  python3-actionlib python3-actionlib-msgs libactionlib-dev
  python3-std-msgs python3-geometry-msgs python3-nav-msgs python3-sensor-msgs
  python3-rosgraph-msgs python3-std-srvs libstd-srvs-dev python3-move-base-msgs libmove-base-msgs-dev
  # run_mission --rviz and its test: rviz, robot_state_publisher, a headless X server
  # (72 packages with their dependencies, about 40 s to install)
  python3-visualization-msgs ros-robot-state-publisher rviz xvfb
  # the multi-host test and bench/run hosts: ip netns, veth, bridge, tc netem (iproute2);
  # iptables for the lossy links on kernels without netem
  iproute2 iptables
)
missing=()
for p in "${debs[@]}"; do
  dpkg-query -W -f='${Status}' "$p" 2>/dev/null | grep -q "install ok installed" || missing+=("$p")
done
if ((${#missing[@]})); then
  echo "setup: installing Debian packages: ${missing[*]}"
  sudo=""
  [ "$(id -u)" -eq 0 ] || sudo=sudo
  $sudo apt-get update -qq
  DEBIAN_FRONTEND=noninteractive $sudo apt-get install -y -q --no-install-recommends "${missing[@]}"
fi

if [ ! -x .venv/bin/python ]; then
  echo "setup: creating .venv from /usr/bin/python3"
  /usr/bin/python3 -m venv --system-site-packages .venv
fi
want=$(sha256sum requirements.txt | cut -d' ' -f1)
if [ "$(cat .venv/.requirements.sha256 2>/dev/null)" != "$want" ]; then
  echo "setup: installing requirements.txt into .venv"
  # (the grep drops pip's notes about package indexes configured on this machine)
  .venv/bin/python -m pip install -q --disable-pip-version-check -r requirements.txt \
    2> >(grep -v "^WARNING: Location .* is ignored" >&2)
  echo "$want" > .venv/.requirements.sha256
fi

# catkin_make is incremental; -DPYTHON_EXECUTABLE makes catkin's relays and tests use .venv.
# -DPython3_EXECUTABLE too: rosbag_storage's CMake config (mrs_mission's recorder) finds
# Debian's pluginlib, which runs ament's templates with CMake's FindPython3, and only an
# interpreter that sees Debian's packages (/usr/lib/python3/dist-packages: ament_package)
# can run them, not whichever python3 is first on the PATH.
# Its output goes to a log unless it fails.
log=build/catkin_make.log
mkdir -p build
if ! catkin_make -DPYTHON_EXECUTABLE="$root/.venv/bin/python" \
    -DPython3_EXECUTABLE="$root/.venv/bin/python" -DCMAKE_BUILD_TYPE=Release \
    >"$log" 2>&1; then
  tail -n 60 "$log"
  echo "setup: catkin_make failed; the whole output is in $log" >&2
  exit 1
fi
echo "setup: done (.venv, devel/)"
