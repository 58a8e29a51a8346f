# Three tori sharing one sea: every ship node gets the '/**' section (same ocean parameters
# and seed -> identical wave grids at equal stamps, no traffic between ships), then its own
# section by fully qualified node name.  Start the nodes in namespaces ship1..ship3:
#   ship_sim_node --ros-args -r __ns:=/ship1 --params-file config/fleet.yaml
# or compose them in one process (docs/ros.md, "Composing ships in one process").  Only ship1
# publishes /clock: several publishers of one clock would interleave slightly different times.
# Every ship names its own REP 105 frames (shipK/odom -> shipK/base_link -> ...), so no two
# ships share a frame on /tf; their odom frames coincide (one sea, one ENU origin), so a viewer
# of the whole fleet adds identity transforms world -> shipK/odom (docs/ros.md, "Frames and TF").
# control.mode is the default auto: each torus holds station on its four azimuth thrusters
# until it gets a target or cmd_vel.
/**:
  ros__parameters:
    ship:
      mesh: builtin:torus
      mass: 500.0                     # kg
    ocean:
      spectrum: ochi
      significant_wave_height: 0.54   # m
      seed: 1
      grid_size: 256
      patch_size: 400.0               # m
    solver:
      frame_rate: 20.0                # Hz
      substeps: 100
/ship1/ship_sim:
  ros__parameters:
    frame_id: ship1/odom
    child_frame_id: ship1/base_link
    center_of_mass_frame_id: ship1/center_of_mass
    imu:
      frame_id: ship1/imu_link
    gps:
      frame_id: ship1/gps_link
    ship:
      initial_position: [-10.0, 0.0, 0.0]   # m
/ship2/ship_sim:
  ros__parameters:
    frame_id: ship2/odom
    child_frame_id: ship2/base_link
    center_of_mass_frame_id: ship2/center_of_mass
    imu:
      frame_id: ship2/imu_link
    gps:
      frame_id: ship2/gps_link
    publish_clock: false
    ship:
      initial_position: [0.0, 0.0, 0.0]     # m
/ship3/ship_sim:
  ros__parameters:
    frame_id: ship3/odom
    child_frame_id: ship3/base_link
    center_of_mass_frame_id: ship3/center_of_mass
    imu:
      frame_id: ship3/imu_link
    gps:
      frame_id: ship3/gps_link
    publish_clock: false
    ship:
      initial_position: [10.0, 0.0, 0.0]    # m
      initial_orientation: [0.0, 0.0, 1.5707963267948966]  # rad, yawed 90 deg
