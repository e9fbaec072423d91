#!/usr/bin/env bash
# make demo: the paper's example as far as the workspace goes (the mission, once it lands).
set -euo pipefail
cd "$(dirname "${BASH_SOURCE[0]}")/.."
echo "== the paper's Fig. 2 specification (specs/paper/fig2.mrs)"
cat specs/paper/fig2.mrs
echo "== synthesize"
rosrun mrs_synthesis synthesize specs/paper/fig2.mrs -o out/fig2
