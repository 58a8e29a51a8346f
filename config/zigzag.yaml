# IMO MSC.137(76) 10/10 zig-zag of the cargo ship in calm water: a straight approach at its
# full-power service speed (15 knots, 7.72 m/s), then at 20 s the rudder to 10 degrees; each
# time the heading has changed by 10 degrees the rudder is reversed.  Layer after cargo.yaml;
# the run summary (summary.json "manoeuvre") gives the initial turning time and distance and
# the first and second overshoot angles, with IMO's limits (which depend on L/V):
#   ship-sim run --params-file config/cargo.yaml --params-file config/zigzag.yaml \
#       --frames 6000 --out runs/zigzag             # 300 s: past the third rudder reversal
/**:
  ros__parameters:
    control:
      mode: actuators                 # propeller, rudder and bow thruster of the builtin
    ocean:
      spectrum: flat                  # calm water, as the trials are specified
      significant_wave_height: 0.0    # m
    ship:
      initial_velocity: [7.72, 0.0, 0.0]   # m/s, world: the approach at service speed
    manoeuvre:
      kind: zigzag
      rudder_angle: 0.174533          # rad, 10 deg (> 0: the first turn is to starboard)
      check_angle: 0.174533           # rad, 10 deg of heading change reverses the rudder
      start_time: 20.0                # s, the first rudder execute
      thrust: 1.0                     # fraction of the propeller's full thrust
