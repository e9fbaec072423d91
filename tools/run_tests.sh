#!/usr/bin/env bash
# Runs every package's tests through catkin (pytest unit tests registered with
# catkin_run_tests_target, rostests with add_rostest), then catkin_test_results, then one
# summary line. Exits non-zero on a failure, an error, or when no test ran.
# Expects the environment of env.sh (make test provides it).
set -uo pipefail
root=$(cd "$(dirname "${BASH_SOURCE[0]}")/.." && pwd)
cd "$root"
results=build/test_results
rm -rf "$results"
# -j1: rostests each start their own master on a free port, but simulation tests keep to
# their time limits more reliably when they do not compete for the two cores.
catkin_make run_tests -j1 2>&1 | tee build/run_tests.log | grep -E \
  '^(-- run_tests.py: execute|FAILED|ERROR|\[ROSTEST\]|\[Testcase|SUMMARY|  \* RESULT)|passed|failed' \
  | grep -v '^-- run_tests.py: verify' || true
echo
catkin_test_results "$results" || true
python tools/test_summary.py "$results"
