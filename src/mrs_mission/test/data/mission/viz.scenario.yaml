# tiny.mrs for the rviz test (mission_rviz.test): no waste comes (it appears only after the
# test), so the mission runs as long as the test needs; R1 drives between Yard and Gate.
regions: ../../../../../maps/home.regions.yaml
robots:
  R1: {pose: [4.0, 3.0, 0.0]}
  R2: {pose: [12.0, 7.5, 0.0]}
objects:
  - {id: w1, type: waste, appear_at: 100000.0, near: R1, distance: 0.6}
  - {id: ball, type: ball, appear_at: 1.0, position: [12.0, 3.0]}
sensors:
  - {robot: R1, name: Waste, object: {type: waste, within: 1.0, held: false}}
