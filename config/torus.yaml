# The thesis torus (§3.2): R = 1 m, r = 0.5 m, 800 near-uniform triangles, 500 kg uniform mass,
# started half submerged (centre of mass on the mean sea surface), 20 fps x 100 sub-steps of
# the composed solver, fluid density 1020 kg/m^3.
# Layer a sea and a damping variant after it, e.g.
#   ship_sim_node --ros-args --params-file config/torus.yaml \
#       --params-file config/sea_mild.yaml --params-file config/damping_none.yaml
#   ship-sim run --params-file config/torus.yaml --params-file config/sea_storm.yaml ...
# On its own (control.mode auto, the default) the torus runs on its four azimuth thrusters and
# holds station until it gets a target; the damping variants pin control.mode force (the thesis).
# Its 0.17 m draft is below the highest crests of sea_mild.yaml and sea_storm.yaml, so the default
# hydrodynamics.model linear falls back to the thesis' pressure model on them, saying why
# (on sea_flat.yaml it runs linear).
# Write floats as floats (1020.0, not 1020); the node accepts integers for doubles anyway.
/**:
  ros__parameters:
    density: 1020.0                   # kg/m^3
    gravity: 9.8                      # m/s^2 (the thesis' value)
    ship:
      mesh: builtin:torus
      mass: 500.0                     # kg
      weights: uniform                # thesis (2.20): mass by triangle area
      initial_position: [0.0, 0.0, 0.0]      # m, centre of mass, world (half submerged)
      initial_orientation: [0.0, 0.0, 0.0]   # rad, roll pitch yaw
      start_at_equilibrium: false
    solver:
      method: composition4            # thesis (2.14), the thesis' "sixth" solver
      frame_rate: 20.0                # Hz
      substeps: 100                   # solver steps per frame
