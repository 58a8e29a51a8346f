# The thesis' model, pinned: every setting whose default a later capability changed, at the value
# the thesis used.  The thesis experiments (ship_sim/experiments/thesis/registry.py) layer this
# file first, and the bit-identity test (test/physics/test_pre_restructure.py) does too, so both
# stay bit-identical while the defaults move on.  Add a line here whenever a default changes.
/**:
  ros__parameters:
    frame_id: world                   # the fixed frame's name before REP 105 (names only)
    hydrostatics:
      method: centroid                # thesis 2.19 at the centroid of each wet triangle
      waterline: corners              # with method clipped: the surface sampled at every corner
    ocean:
      precision: float64              # exact phases and a complex128 FFT every frame
    solver:
      precision: float64              # float64 triangle sums
    control:
      mode: force                     # thesis 2.24: the PID force at the centre of mass
    hydrodynamics:
      model: thesis                   # thesis 2.19: pressure rho g (eta - z), no radiation
      roll_damping_method: given      # no viscous roll damping (zeta and b2 both 0)
