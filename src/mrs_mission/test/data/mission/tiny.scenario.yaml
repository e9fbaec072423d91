# The world of tiny.mrs (mission unit tests): waste turns up next to R1 at 10 s.
regions: ../../../../../maps/home.regions.yaml
robots:
  R1: {pose: [4.0, 3.0, 0.0]}
  R2: {pose: [12.0, 7.5, 0.0]}
objects:
  - {id: w1, type: waste, appear_at: 10.0, near: R1, distance: 0.6}
  - {id: ball, type: ball, appear_at: 1.0, position: [12.0, 3.0]}
sensors:
  - {robot: R1, name: Waste, object: {type: waste, within: 1.0, held: false}}
effects:
  - {robot: R1, action: Pick, do: pick, object: {type: waste, within: 1.0, held: false}}
  - {robot: R1, action: Pick, do: remove, robot_in: Gate, object: {type: waste, held: self},
     event: dropped}
