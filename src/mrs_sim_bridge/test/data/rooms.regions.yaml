# Regions of the test map rooms.yaml (see draw_maps.py). Specific regions come first:
# a point in Dustbin is also in House, and region_at gives the first.
map: rooms.yaml
regions:
  - name: Dustbin
    polygon: [[0.1, 0.1], [1.5, 0.1], [1.5, 1.5], [0.1, 1.5]]
  - name: Mailbox
    polygon: [[10.4, 0.1], [11.9, 0.1], [11.9, 1.5], [10.4, 1.5]]
  - name: Gate
    polygon: [[10.5, 3.0], [11.9, 3.0], [11.9, 5.0], [10.5, 5.0]]
  - name: House
    polygon: [[0.1, 0.1], [5.95, 0.1], [5.95, 7.9], [0.1, 7.9]]
  - name: Yard
    polygon: [[6.05, 0.1], [11.9, 0.1], [11.9, 7.9], [6.05, 7.9]]
