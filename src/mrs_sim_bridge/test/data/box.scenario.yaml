# The box map: R1 faces the east wall (inner face x = 7.9 m) from 6.7 m away;
# R2 and R3 face each other 3 m apart on y = 3.0.
description: walls and robot-robot contacts
map: box.yaml
robots:
  R1: {pose: [1.0, 1.0, 0.0]}
  R2: {pose: [2.0, 3.0, 0.0]}
  R3: {pose: [5.0, 3.0, 3.141592653589793], radius: 0.25}
