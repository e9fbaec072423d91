# Three rooms in a row with a 1 m door between neighbours (unit-test data).
map: rooms.yaml
regions:
  - name: A
    polygon: [[0.0, 0.0], [2.0, 0.0], [2.0, 2.0], [0.0, 2.0]]
  - name: B
    polygon: [[2.0, 0.0], [4.0, 0.0], [4.0, 2.0], [2.0, 2.0]]
  - name: C
    polygon: [[4.0, 0.0], [6.0, 0.0], [6.0, 2.0], [4.0, 2.0]]
