# The world of specs/two_robots.mrs (the paper's Fig. 2): two robots on maps/office.yaml
# that do not move; there are no objects, sensors or effects, the robots only read each
# other's propositions. Run it for a while:
#   rosrun mrs_mission run_mission specs/two_robots.mrs --scenario specs/two_robots.scenario.yaml --duration 30
description: the paper's Fig. 2 - two robots reading each other's actions
regions: ../maps/office.regions.yaml
robots:
  R1: {pose: [7.5, 9.5, 0.0]}              # in Office2
  R2: {pose: [7.5, 3.0, 0.0]}              # in Storage
