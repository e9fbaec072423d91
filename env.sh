# Source this file from the repository root (or anywhere): `source env.sh`.
# It gives the shell the virtual environment and the catkin workspace, so that `rosrun`
# finds every package and `python` can import the ROS packages and ours.
_mrs_root=$(cd "$(dirname "${BASH_SOURCE[0]:-$0}")" && pwd)
if [ ! -f "$_mrs_root/devel/setup.bash" ] || [ ! -x "$_mrs_root/.venv/bin/python" ]; then
  echo "env.sh: the workspace is not set up yet; run 'make setup' in $_mrs_root first" >&2
else
  # shellcheck disable=SC1091
  . "$_mrs_root/.venv/bin/activate"
  # shellcheck disable=SC1091
  . "$_mrs_root/devel/setup.bash"
fi
unset _mrs_root
