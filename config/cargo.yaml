# The cargo ship (thesis §3.3, the "Maersk Arun"; here the procedural builtin:cargo): 1.2e7 kg,
# default painting heavier low and slightly toward the bow, simulated on its even proxy mesh
# and displayed with its coarse render mesh; 20 fps x 100 sub-steps of the composed solver.
# Layer a sea and a damping variant after it (see torus.yaml); cargo_nose_heavy.yaml after
# this file gives the §3.6 painting.  On its own (control.mode auto, the default) the ship runs
# on its propeller, rudder and bow thruster and holds station until it gets a target, with
# linear seakeeping (hydrodynamics.model linear: added mass, radiation, diffraction) from its
# shipped database and Ikeda's roll damping; the
# thesis presets (damping_*.yaml, pid_animation.yaml, art_storm.yaml, cargo_nose_heavy.yaml)
# pin control.mode force, the thesis' PID force at the centre of mass.
/**:
  ros__parameters:
    density: 1020.0                   # kg/m^3
    gravity: 9.8                      # m/s^2
    ship:
      mesh: builtin:cargo
      mass: 12000000.0                # kg
      weights: ''                     # '' = the built-in's default painting
      initial_position: [0.0, 0.0, 0.0]      # m, centre of mass, world
      initial_orientation: [0.0, 0.0, 0.0]   # rad, roll pitch yaw
      start_at_equilibrium: true      # thesis §3.5: start at calm-water rest (x, y, yaw kept)
    solver:
      method: composition4
      frame_rate: 20.0                # Hz
      substeps: 100
