# The world of specs/patrol.mrs: intruders show up in the middle corridor while the guard
# patrols; its camera sees the whole corridor.
# Run it: rosrun mrs_mission run_mission specs/patrol.mrs --scenario specs/patrol.scenario.yaml --duration 150
description: a guard patrols the corridors; intruders come into the middle one
regions: ../maps/office.regions.yaml
seed: 3
robots:
  Guard: {pose: [1.5, 6.0, 0.0]}             # at the west end of the corridors
objects:
  - {id: intruder1, type: intruder, appear_at: 12.0, disappear_at: 32.0, region: CorridorMid}
  - {id: intruder2, type: intruder, appear_at: 70.0, disappear_at: 90.0, region: CorridorMid}
sensors:
  - {robot: Guard, name: Intruder, object: {type: intruder, region: CorridorMid}}
