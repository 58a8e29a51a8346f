# The thesis' model, pinned: every setting whose default a later capability changed, at the value
# the thesis used.  The thesis experiments (ship_sim/experiments/thesis/registry.py) layer this
# file first, and the bit-identity test (test/physics/test_pre_restructure.py) does too, so both
# stay bit-identical while the defaults move on.  Add a line here whenever a default changes.
/**:
  ros__parameters:
    hydrostatics:
      method: centroid                # thesis 2.19 at the centroid of each wet triangle
