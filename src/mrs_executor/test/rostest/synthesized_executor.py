#!/usr/bin/env python3
"""An executor on an automaton synthesized at test time (rostests only).

    <node pkg="mrs_executor" type="synthesized_executor.py" name="executor" ns="R1"
          args="--spec SPEC.mrs --out DIR --robot R1 [--semantics fastslow]"> ...

Runs `rosrun mrs_synthesis synthesize SPEC -o DIR`, then replaces itself (same process,
same node name and params) with the executor node given `_automaton:=DIR/ROBOT.automaton.json`.
(`rosrun` execs the executor in turn, so roslaunch keeps supervising the same process.)
"""

import argparse
import os
import subprocess
import sys


def main():
    parser = argparse.ArgumentParser()
    parser.add_argument("--spec", required=True)
    parser.add_argument("--out", required=True)
    parser.add_argument("--robot", required=True)
    parser.add_argument("--semantics", default="sync", choices=("sync", "fastslow"))
    args, rest = parser.parse_known_args()
    os.makedirs(args.out, exist_ok=True)
    proc = subprocess.run(["rosrun", "mrs_synthesis", "synthesize", args.spec, "-o", args.out,
                           "--semantics", args.semantics],
                          capture_output=True, text=True, timeout=300)
    if proc.returncode != 0:
        sys.stderr.write(f"synthesize {args.spec} failed ({proc.returncode}):\n"
                         f"{proc.stdout}{proc.stderr}")
        raise SystemExit(2)
    path = os.path.join(args.out, f"{args.robot}.automaton.json")
    os.execvp("rosrun", ["rosrun", "mrs_executor", "executor", f"_automaton:={path}"] + rest)


if __name__ == "__main__":
    main()
