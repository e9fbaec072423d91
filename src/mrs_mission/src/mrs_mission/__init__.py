"""Missions end to end (ROS-free core): plan the processes of a mission, run them as a
group on one host or several, follow the mission as it goes, and analyse its recording.

The package sits above mrs_executor (the robots' nodes it starts) and mrs_sim_bridge (the
simulator and its scenario reader): docs/packaging.md "Packages".

- `preflight`: does the specification fit the scenario (before synthesis);
- `synth`: synthesis with automata reused while a robot's game is unchanged;
- `team`: the team check before a mission;
- `plan`: which processes (`rosrun` command lines) a mission runs and when each is ready;
- `rviz`: what `--rviz` adds (URDF parameters, mission_viz, robot_state_publisher, rviz);
- `hosts`, `testbed`, `traffic`: hosts files, network namespaces standing in for hosts,
  and the bytes a mission sends between hosts;
- `procs`, `watchdog`: a process group started in order and stopped in stages, and the
  watchdog that stops it when the runner dies;
- `master`: a free port, roscore on loopback, the master's XML-RPC API;
- `records`, `recovery`: the messages of a mission as plain values; a bag left open;
- `monitor`, `progress`: the runner's event lines and end conditions; which scenario
  objects are handled;
- `analysis`: trajectories, timelines, events and reaction latencies of a recording;
- `runcheck`, `continuous`: each robot's recorded steps, and its formulas on ground truth
  at every instant, checked against its spec;
- `plots`, `report`, `report_md`: the report's pictures, its JSON summary and its Markdown;
- `viz`: what rviz shows (markers, URDF, the .rviz configuration).

The ROS parts are `ros_mission` (the runner), `ros_report` and `ros_viz` (mission_viz).
"""
