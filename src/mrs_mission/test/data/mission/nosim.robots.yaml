# For the rostest mission_nosim.test: R1 is a robot that already exists, played by a
# sim_bridge started on its own in the namespace /hw (its topics /hw/R1/scan, ...). The
# runner starts our localizer, navigator and executor for it in /R1, remapped onto these.
R1:
  topics: {scan: /hw/R1/scan, odom: /hw/R1/odom, cmd_vel: /hw/R1/cmd_vel, sensors: /hw/R1/sensors}
  frames: {map: map, odom: R1/odom, base: R1/base_link}
  localization: ours
  initial_pose: [2.0, 2.0, 0.0]
  navigation: ours
  radius: 0.2
  region: Yard
  # the simulator's noise (docs/navigation.md), with a known start
  localizer_params: {laser_max_beams: 60, laser_sigma_hit: 0.1, update_min_d: 0.1,
                     update_min_a: 0.2, odom_alpha1: 0.05, odom_alpha2: 0.05, odom_alpha3: 0.05,
                     odom_alpha4: 0.05, initial_cov_xx: 0.01, initial_cov_yy: 0.01,
                     initial_cov_aa: 0.01}
