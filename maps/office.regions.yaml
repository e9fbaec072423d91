# Regions of office.yaml, written by maps/generate.py.
map: office.yaml
robot_radius: 0.2   # [m]
regions:
  - name: Office1
    polygon: [[0.0, 7.0], [5.0, 7.0], [5.0, 12.0], [0.0, 12.0]]
  - name: Office2
    polygon: [[5.0, 7.0], [10.0, 7.0], [10.0, 12.0], [5.0, 12.0]]
  - name: Meeting
    polygon: [[10.0, 7.0], [15.0, 7.0], [15.0, 12.0], [10.0, 12.0]]
  - name: Kitchen
    polygon: [[15.0, 7.0], [20.0, 7.0], [20.0, 12.0], [15.0, 12.0]]
  - name: Lab
    polygon: [[0.0, 0.0], [5.0, 0.0], [5.0, 5.0], [0.0, 5.0]]
  - name: Storage
    polygon: [[5.0, 0.0], [10.0, 0.0], [10.0, 5.0], [5.0, 5.0]]
  - name: PrintRoom
    polygon: [[10.0, 0.0], [15.0, 0.0], [15.0, 5.0], [10.0, 5.0]]
  - name: Reception
    polygon: [[15.0, 0.0], [20.0, 0.0], [20.0, 5.0], [15.0, 5.0]]
  - name: CorridorWest
    polygon: [[0.0, 5.0], [6.0, 5.0], [6.0, 7.0], [0.0, 7.0]]
  - name: CorridorMid
    polygon: [[6.0, 5.0], [14.0, 5.0], [14.0, 7.0], [6.0, 7.0]]
  - name: CorridorEast
    polygon: [[14.0, 5.0], [20.0, 5.0], [20.0, 7.0], [14.0, 7.0]]
