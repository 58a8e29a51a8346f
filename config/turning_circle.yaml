# IMO MSC.137(76) turning circle of the cargo ship in calm water: a straight approach at its
# full-power service speed (15 knots, 7.72 m/s), then at 20 s the rudder to 35 degrees (to
# starboard) and held, the propeller at full thrust throughout.  Layer after cargo.yaml; the
# run summary (summary.json "manoeuvre") gives advance, transfer, tactical and steady turning
# diameters in m and ship lengths, with IMO's limits (advance 4.5 L, tactical diameter 5 L):
#   ship-sim run --params-file config/cargo.yaml --params-file config/turning_circle.yaml \
#       --frames 8000 --out runs/turning_circle       # 400 s, well past a 360-degree turn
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
      kind: turning_circle
      rudder_angle: 0.610865          # rad, 35 deg (> 0: turns to starboard)
      start_time: 20.0                # s, the rudder execute
      thrust: 1.0                     # fraction of the propeller's full thrust
