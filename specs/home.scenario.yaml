# The world of specs/home_service.mrs (the paper's Sect. IV, Fig. 5) on maps/home.yaml.
# R1 patrols the yard: waste turns up next to it, it picks it up and throws it into the
# dustbin (outside, in the south-east corner), and it fetches the mail R2 put into the
# postbox. R2 waits outside, in the north-east: when mail comes it delivers it to the
# postbox. R3 watches the gate from outside: a thief walks up to the gate from the
# north-east, R3 catches it from where it stands (within 3.5 m) and calls R1, who comes
# to the gate.
# Two waste items, two mail deliveries and a thief in about four minutes.
# Run it: rosrun mrs_mission run_mission specs/home_service.mrs --scenario specs/home.scenario.yaml
description: home service (Zhao et al., Fig. 5) - waste, mail and a thief
regions: ../maps/home.regions.yaml
seed: 1
robots:
  R1: {pose: [4.0, 3.0, 0.0]}               # in the Yard
  R2: {pose: [13.0, 8.5, 3.1416]}           # Outside, north-east, facing the postbox
  R3: {pose: [10.0, 2.5, 2.3562]}           # Outside, south of the gate, facing it
objects:
  - {id: waste1, type: waste, appear_at: 20.0, near: R1, distance: 0.6}
  - {id: mail1, type: mail, appear_at: 40.0, region: Outside, tag: waiting}
  - id: thief1
    type: thief
    appear_at: 90.0
    position: [13.0, 8.5]
    path: [[9.5, 6.5], [8.3, 5.0]]         # ends in the Gate, just outside the fence
    speed: 0.5
  - {id: waste2, type: waste, appear_at: 170.0, near: R1, distance: 0.6}
  - {id: mail2, type: mail, appear_at: 185.0, region: Outside, tag: waiting}
sensors:
  - {robot: R1, name: Waste, object: {type: waste, within: 1.0, held: false}}
  - {robot: R2, name: Mailbox, object: {type: mail, tag: waiting}}
  - {robot: R3, name: Thief, object: {type: thief, region: Gate}}
effects:
  - {robot: R1, action: Pick, do: pick, object: {type: waste, within: 1.0, held: false}}
  - {robot: R1, action: Drop, do: remove, robot_in: Dustbin, all: true,
     object: {type: waste, held: self}, event: dropped}
  - {robot: R2, action: Deliver, do: place, robot_in: Postbox, to: Postbox,
     object: {type: mail, tag: waiting}, set_tag: delivered, event: delivered}
  - {robot: R1, action: Fetch, do: pick, robot_in: Postbox, all: true,
     object: {type: mail, tag: delivered}, set_tag: fetched, event: fetched}
  - {robot: R1, action: Catch, do: remove, robot_in: Gate,
     object: {type: thief, within: 2.0}, event: caught}
  - {robot: R3, action: CatchThief, do: remove,
     object: {type: thief, region: Gate, within: 3.5}, event: caught}
