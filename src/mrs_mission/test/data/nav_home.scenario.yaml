# One robot on the paper's home map (maps/home, Fig. 5) for the navigation rostests:
# no objects, no sensors; the robot starts in the Yard.
description: navigation test, R1 alone on the home map
regions: ../../../../maps/home.regions.yaml
seed: 7
robots:
  R1: {pose: [2.0, 2.0, 0.0], radius: 0.2, max_linear: 0.5, max_angular: 2.0}
