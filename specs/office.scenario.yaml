# The world of specs/office.mrs on maps/office.yaml: parcels arrive at the reception
# desk, printouts come out in the print room, and a spill appears in the lab.
# Run it: rosrun mrs_mission run_mission specs/office.mrs --scenario specs/office.scenario.yaml --until-done
description: office team - parcels to the lab, printouts to the meeting, spills mopped
regions: ../maps/office.regions.yaml
seed: 2
robots:
  Desk: {pose: [18.5, 1.5, 1.5708]}         # in the Reception, behind the desk
  Courier: {pose: [16.5, 3.0, 1.5708]}      # in the Reception, facing the door
  Runner: {pose: [12.5, 7.8, -1.5708]}      # in the Meeting room, by the door
  Cleaner: {pose: [2.5, 8.0, -1.5708]}      # in Office1
objects:
  - {id: parcel1, type: parcel, appear_at: 10.0, position: [18.0, 3.5], tag: waiting}
  - {id: printout1, type: printout, appear_at: 20.0, position: [12.5, 2.5], tag: new}
  - {id: spill1, type: spill, appear_at: 100.0, position: [2.5, 2.5]}
  - {id: printout2, type: printout, appear_at: 110.0, position: [12.5, 2.5], tag: new}
  - {id: parcel2, type: parcel, appear_at: 160.0, position: [18.0, 3.5], tag: waiting}
sensors:
  - {robot: Desk, name: Parcel, object: {type: parcel, tag: waiting}}
  - {robot: Runner, name: Printout, object: {type: printout, tag: new}}
  - {robot: Cleaner, name: Spill, object: {type: spill}}
effects:
  - {robot: Courier, action: Load, do: pick, robot_in: Reception,
     object: {type: parcel, tag: waiting}, set_tag: loaded, event: loaded}
  - {robot: Courier, action: Unload, do: drop, robot_in: Lab,
     object: {type: parcel, held: self}, set_tag: delivered, event: delivered}
  - {robot: Runner, action: Take, do: pick, robot_in: PrintRoom, all: true,
     object: {type: printout, tag: new}, set_tag: taken, event: taken}
  - {robot: Runner, action: Give, do: drop, robot_in: Meeting, all: true,
     object: {type: printout, held: self}, set_tag: delivered, event: delivered}
  - {robot: Cleaner, action: Mop, do: remove, robot_in: Lab, all: true,
     object: {type: spill}, event: mopped}
