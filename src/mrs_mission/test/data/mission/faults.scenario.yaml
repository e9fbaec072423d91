# tiny.scenario.yaml with its waste out of R1's way (in the dustbin, far from the yard and
# the gate, never within its sensor's 1 m), for the rostest mission_faults: R1 drives from
# the yard to the gate. (With tiny's waste, which turns up next to R1 at 10 s, R1 is by then
# commanded to the gate, so under fast/slow semantics the waste breaks its assumption
# G(!Yard -> X !Waste): its executor halts, rightly, and the faults test cannot go on.)
regions: ../../../../../maps/home.regions.yaml
robots:
  R1: {pose: [4.0, 3.0, 0.0]}
  R2: {pose: [12.0, 7.5, 0.0]}
objects:
  - {id: w1, type: waste, appear_at: 1.0, position: [15.0, 1.0]}
  - {id: ball, type: ball, appear_at: 1.0, position: [12.0, 3.0]}
sensors:
  - {robot: R1, name: Waste, object: {type: waste, within: 1.0, held: false}}
effects:
  - {robot: R1, action: Pick, do: pick, object: {type: waste, within: 1.0, held: false}}
  - {robot: R1, action: Pick, do: remove, robot_in: Gate, object: {type: waste, held: self},
     event: dropped}
