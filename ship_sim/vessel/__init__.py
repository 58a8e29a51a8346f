"""The vessel: actuators, thrust allocation, autopilot, manoeuvring resistance, wind, current.

Used when ``control.mode`` is ``actuators`` (docs/vessel.md): :mod:`~ship_sim.vessel.actuators`
(the actuator list and rudder lift), :mod:`~ship_sim.vessel.allocation` (bounded least-squares
thrust allocation), :mod:`~ship_sim.vessel.resistance` (hull quantities from the mesh, ITTC-57,
cross-flow drag), :mod:`~ship_sim.vessel.environment` (wind, current) and
:mod:`~ship_sim.vessel.model` (the :class:`Vessel` the Simulation owns).
"""
