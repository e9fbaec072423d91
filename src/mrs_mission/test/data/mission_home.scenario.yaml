# The home-service mission of specs/home_service.mrs for the rostest mission_home.test:
# the world of specs/home.scenario.yaml, events closer together (about 3 minutes):
# waste next to R1 at 5 s, mail at 10 s, a thief at 60 s, waste at 110 s (R1 is back in
# the yard by then), mail at 115 s.
description: home service (Zhao et al., Fig. 5) - waste, mail and a thief
regions: ../../../../maps/home.regions.yaml
seed: 1
robots:
  R1: {pose: [4.0, 3.0, 0.0]}               # in the Yard
  R2: {pose: [13.0, 8.5, 3.1416]}           # Outside, north-east, facing the postbox
  R3: {pose: [10.0, 2.5, 2.3562]}           # Outside, south of the gate, facing it
objects:
  - {id: waste1, type: waste, appear_at: 5.0, near: R1, distance: 0.6}
  - {id: mail1, type: mail, appear_at: 10.0, region: Outside, tag: waiting}
  - id: thief1
    type: thief
    appear_at: 60.0
    position: [13.0, 8.5]
    path: [[9.5, 6.5], [8.3, 5.0]]         # ends in the Gate, just outside the fence
    speed: 0.5
  - {id: waste2, type: waste, appear_at: 110.0, near: R1, distance: 0.6}
  - {id: mail2, type: mail, appear_at: 115.0, region: Outside, tag: waiting}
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
