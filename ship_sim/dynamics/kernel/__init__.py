"""The compiled frame step: all solver sub-steps x all triangles of one frame in ONE numba call.

One module per concern:

- :mod:`~ship_sim.dynamics.kernel.frame`: the frame driver :func:`advance_frame` (the
  drift/kick sequence of a solver step, thesis 2.13/2.14);
- :mod:`~ship_sim.dynamics.kernel.rigid`: rigid-body flows and rotations (drift 2.8/2.10, the
  free rigid body of the ``momentum`` mode, the kick's velocity change 2.5/2.9);
- :mod:`~ship_sim.dynamics.kernel.forces`: the hydrostatic load over the triangle table
  (thesis 2.19, waterline clipping), :func:`hydrostatic_world`; in float32, two phases per
  block of triangles, for ``solver.precision: float32``;
- :mod:`~ship_sim.dynamics.kernel.window`: the ocean window under the hull and the surface
  height there (the sampler itself is :mod:`ship_sim.ocean.sampler`);
- :mod:`~ship_sim.dynamics.kernel.terms`: PID, heading controller and damping terms;
- :mod:`~ship_sim.dynamics.kernel.froude_krylov`: the incident wave pressure on the
  instantaneous wetted surface (``hydrodynamics.froude_krylov: nonlinear``);
- :mod:`~ship_sim.dynamics.kernel.radiation`: the linear seakeeping kick (Cummins' radiation
  states, added mass, wave excitation, viscous roll damping);
- :mod:`~ship_sim.dynamics.kernel.vessel`: thrust, manoeuvring resistance and wind
  (``control.mode: actuators``).

The packed arrays (state, parameters, modes, triangle and vertex tables, outputs) are declared
once in :mod:`ship_sim.dynamics.layout`; their constants are re-exported here because they are
the kernel's calling convention.  The rotation formulas are :mod:`ship_sim.geometry.rotation`.

Nothing allocates inside the sub-step loop.  Every function is compiled with ``cache=True``;
:mod:`~ship_sim.dynamics.kernel.caching` keys that cache to all the files the kernel is built
of, so an edit of any of them recompiles it.
"""
from ship_sim.dynamics import control, layout
from ship_sim.dynamics.kernel import (caching, forces, frame, froude_krylov, radiation, rigid,
                                      terms, vessel, window)
from ship_sim.dynamics.kernel.forces import (active_rows, evaluate, hydrostatic_body,
                                             hydrostatic_world, make_window)
from ship_sim.dynamics.kernel.frame import advance_frame, advance_frame_levels
from ship_sim.dynamics.kernel.froude_krylov import froude_krylov_world
from ship_sim.dynamics.kernel.rigid import (drift, state_matrix, sync_angular,
                                            world_inertia_apply, world_inverse_inertia_apply)
from ship_sim.dynamics.kernel.window import (fill_window, grid_bound, hermite_basis,
                                             hull_in_window, setup_window,
                                             WINDOW_NODES_PER_SAMPLE)
from ship_sim.dynamics.layout import *  # noqa: F401,F403  (the calling convention, see above)
from ship_sim.geometry import rotation
from ship_sim.ocean import sampler

caching.bind_to_sources((forces, frame, froude_krylov, radiation, rigid, terms, vessel, window),
                        (caching, control, forces, frame, froude_krylov, layout, radiation,
                         rigid, rotation, sampler, terms, vessel, window))

__all__ = ['active_rows', 'advance_frame', 'advance_frame_levels', 'drift', 'evaluate',
           'fill_window', 'froude_krylov_world', 'grid_bound',
           'hermite_basis', 'hull_in_window', 'hydrostatic_body', 'hydrostatic_world',
           'make_window', 'setup_window', 'state_matrix', 'sync_angular',
           'WINDOW_NODES_PER_SAMPLE', 'world_inertia_apply', 'world_inverse_inertia_apply',
           *layout.__all__]
