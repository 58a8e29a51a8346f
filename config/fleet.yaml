# Three tori sharing one sea: every ship node gets the '/**' section (same ocean parameters
# and seed -> identical wave grids at equal stamps, no traffic between ships), then its own
# section by fully qualified node name.  Start the nodes in namespaces ship1..ship3:
#   ship_sim_node --ros-args -r __ns:=/ship1 --params-file config/fleet.yaml
# or compose them in one process (docs/ros.md, "Composing ships in one process").  Only ship1
# publishes /clock: several publishers of one clock would interleave slightly different times.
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
    ship:
      initial_position: [-10.0, 0.0, 0.0]   # m
/ship2/ship_sim:
  ros__parameters:
    publish_clock: false
    ship:
      initial_position: [0.0, 0.0, 0.0]     # m
/ship3/ship_sim:
  ros__parameters:
    publish_clock: false
    ship:
      initial_position: [10.0, 0.0, 0.0]    # m
      initial_orientation: [0.0, 0.0, 1.5707963267948966]  # rad, yawed 90 deg
