"""The rigid body in time (thesis §2.1, §2.5): packed layouts, the compiled kernel, integrators,
control, the instability guard and :class:`~ship_sim.dynamics.simulation.Simulation`."""
