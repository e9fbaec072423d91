# The world of specs/office6.mrs on maps/office.yaml: the office of office.scenario.yaml
# (parcels at the reception desk, printouts in the print room, a spill in the lab), and
# the print room's paper tray running empty (the Runner calls the Stocker, who refills it)
# and coffee orders in the kitchen (the Barista brews and serves them at the reception).
# Run it: rosrun mrs_mission run_mission specs/office6.mrs --scenario specs/office6.scenario.yaml --until-done
description: office team of six - parcels, printouts, a spill, an empty tray, coffee orders
regions: ../maps/office.regions.yaml
seed: 2
robots:
  Desk: {pose: [18.5, 1.5, 1.5708]}         # in the Reception, behind the desk
  Courier: {pose: [16.5, 3.0, 1.5708]}      # in the Reception, facing the door
  Runner: {pose: [12.5, 7.8, -1.5708]}      # in the Meeting room, by the door
  Cleaner: {pose: [2.5, 8.0, -1.5708]}      # in Office1
  Stocker: {pose: [7.5, 3.0, 1.5708]}       # in the Storage room, north of the shelves
  Barista: {pose: [17.5, 9.5, -1.5708]}     # in the Kitchen
objects:
  - {id: parcel1, type: parcel, appear_at: 10.0, position: [18.0, 3.5], tag: waiting}
  - {id: printout1, type: printout, appear_at: 20.0, position: [12.5, 2.5], tag: new}
  - {id: order1, type: order, appear_at: 30.0, position: [18.5, 10.5], tag: new}
  - {id: tray1, type: tray, appear_at: 60.0, position: [13.5, 1.0], tag: empty}
  - {id: spill1, type: spill, appear_at: 100.0, position: [2.5, 2.5]}
  - {id: printout2, type: printout, appear_at: 110.0, position: [12.5, 2.5], tag: new}
  - {id: order2, type: order, appear_at: 150.0, position: [18.5, 10.5], tag: new}
  - {id: parcel2, type: parcel, appear_at: 160.0, position: [18.0, 3.5], tag: waiting}
sensors:
  - {robot: Desk, name: Parcel, object: {type: parcel, tag: waiting}}
  - {robot: Runner, name: Printout, object: {type: printout, tag: new}}
  - {robot: Runner, name: Empty, object: {type: tray, tag: empty}}
  - {robot: Cleaner, name: Spill, object: {type: spill}}
  - {robot: Barista, name: Order, object: {type: order, tag: new}}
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
  - {robot: Stocker, action: Refill, do: tag, robot_in: PrintRoom,
     object: {type: tray, tag: empty}, set_tag: full, event: refilled}
  - {robot: Barista, action: Brew, do: pick, robot_in: Kitchen,
     object: {type: order, tag: new}, set_tag: brewed, event: brewed}
  - {robot: Barista, action: Serve, do: drop, robot_in: Reception,
     object: {type: order, held: self}, set_tag: served, event: served}
