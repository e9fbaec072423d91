"""Missions end to end (ROS-free core): plan the processes of a mission, run them as a
group, follow the mission as it goes, and analyse its recording.

- `plan`: which processes (`rosrun` command lines) a mission runs and when each is ready;
- `rviz`: what `--rviz` adds (URDF parameters, mission_viz, robot_state_publisher, rviz);
- `procs`: a process group started in order and stopped in stages;
- `master`: a free port, roscore on loopback, the master's XML-RPC API;
- `synth`: synthesis with automata reused while a robot's game is unchanged;
- `team`: the team check before a mission (issue 10), when installed;
- `records`: the messages of a mission as plain values;
- `monitor`: the runner's event lines and end conditions;
- `progress`: which scenario objects are handled;
- `analysis`: trajectories, timelines, events and reaction latencies of a recording;
- `runcheck`: the recorded steps of each robot checked against its spec's guarantees;
- `plots`, `report`, `report_md`: the report's pictures, its JSON summary and its Markdown.

The ROS parts are `mrs_executor.ros_mission` (the runner) and `mrs_executor.ros_report`.
"""
