# The paper's home-service example (Zhao et al., Fig. 5) on the test map rooms.yaml:
# R1 picks up waste and catches thieves, R2 delivers mail, R3 guards the gate.
description: waste, mail and a thief on the rooms test map
regions: rooms.regions.yaml
seed: 3
robots:
  R1: {pose: [3.0, 2.0, 0.0]}
  R2: {pose: [9.0, 1.0, 0.0]}
  R3: {pose: [10.0, 4.0, 0.0]}
objects:
  - {id: waste1, type: waste, appear_at: 2.0, position: [3.6, 2.3]}
  - {id: waste2, type: waste, appear_at: 30.0, region: House}
  - {id: mail1, type: mail, appear_at: 5.0, position: [7.0, 1.0], tag: waiting}
  - id: thief1
    type: thief
    appear_at: 10.0
    position: [11.5, 7.0]
    path: [[11.2, 4.0], [11.5, 2.0]]
    speed: 0.4
    disappear_at: 40.0
sensors:
  - {robot: R1, name: Waste, object: {type: waste, within: 1.0, held: false}}
  - {robot: R1, name: Carrying, object: {type: waste, held: self}}
  - {robot: R2, name: Mailbox, object: {type: mail, tag: waiting}}
  - {robot: R3, name: Thief, object: {type: thief, region: Gate}}
effects:
  - {robot: R1, action: Pick, do: pick, object: {type: waste, within: 1.0, held: false}}
  - {robot: R1, action: Drop, do: remove, robot_in: Dustbin, object: {type: waste, held: self},
     event: dropped, all: true}
  - {robot: R2, action: Deliver, do: place, to: Mailbox, object: {type: mail, tag: waiting},
     set_tag: delivered, event: delivered}
  - {robot: R1, action: Fetch, do: pick, object: {type: mail, tag: delivered}, set_tag: fetched,
     event: fetched}
  - {robot: R1, action: Catch, do: remove, fires: rising, object: {type: thief, within: 1.5},
     event: caught}
  - {robot: R3, action: CatchThief, do: remove, object: {type: thief, within: 2.0}, event: caught}
