"""The vessel a robotics stack drives: autopilot -> thrust allocation -> actuators.

:class:`Vessel` is owned by the :class:`~ship_sim.dynamics.simulation.Simulation` when the
effective ``control.mode`` is ``actuators`` (``sim.vessel``; ``None`` in ``force`` mode).
Once per frame (a zero-order hold at ``solver.frame_rate``, the control rate), before the
compiled frame, :meth:`Vessel.update`:

1. the autopilot gives a body wrench demand (surge N, sway N, yaw N m):
   - a body velocity target (:meth:`set_body_velocity_target`, cmd_vel) or a world velocity
     target with no position target (``sim.set_target(velocity=...)``): the velocity loop,
     tau = M (v_t - v) / T_v + its integral (time 4 T_v) + the resistance at the target
     (feed-forward), T_v = ``vessel.velocity_time_constant``; the heading held meanwhile
     when a world velocity is tracked;
   - no target and no command yet (a ship just started or reset): station keeping at the
     start pose (below), so wind and current do not carry an idle ship away; the first
     target, velocity target, direct command or :meth:`stop` ends it until a reset;
   - a position target: the PID (2.24) in the horizontal plane with the ``pid.*`` gains when
     ``pid.enabled`` (else station-keeping gains of natural period ``vessel.station_period``,
     critically damped: kp = M w^2, kd = 2 M w), its world force turned into the body frame,
     and the heading PID (``pid.heading.*``, or the same station gains on I_zz);
2. direct commands (:meth:`command_thrust`, :meth:`command_azimuth`, :meth:`command_rudder`)
   take their actuators out of the allocation (their force is subtracted from the demand);
3. the allocation (:mod:`ship_sim.vessel.allocation`) spreads the rest over the others;
4. the actuators respond: thrust first order, T -> T_c + (T - T_c) e^(-dt/tau) (the frame
   uses its mean over the frame), azimuth and rudder angles at most ``rate_limit`` dt per
   frame; a propeller with an open-water line delivers the thrust of its setting at the
   advance ratio (:mod:`ship_sim.vessel.actuators`); rudder lift and drag from the inflow
   (ship speed, or a propeller's slipstream u^2 + 8 T / (rho pi D^2) by momentum theory; the
   sway velocity at the rudder, v + x_R r) at the angle of attack;
5. the actuators' wrench about the centre of mass (each force at its mount point, so it rolls
   and pitches the ship) goes to the kernel for the frame; resistance, cross-flow drag and wind
   are evaluated at every kick inside it (:mod:`ship_sim.dynamics.kernel.vessel`).
"""
from __future__ import annotations

from dataclasses import dataclass, field
import logging
import math
from typing import Optional

import numpy as np

from ship_sim.dynamics import layout
from ship_sim.dynamics.control import control_settings, trajectory_target
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.vessel import allocation as alloc
from ship_sim.vessel.actuators import Actuator, parse_actuators
from ship_sim.vessel.environment import current_velocity, wind_velocity
from ship_sim.vessel.resistance import (check_curve, clarke_derivatives, curve_resistance,
                                        hull_geometry, surge_resistance)

#: vessel.* overrides of the primed derivatives, in the order Y'_v, Y'_r, N'_v, N'_r.
DERIVATIVE_PARAMETERS = ('vessel.derivative_yv', 'vessel.derivative_yr',
                         'vessel.derivative_nv', 'vessel.derivative_nr')

#: Largest velocity target accepted, m/s (and rad/s for the yaw rate).
MAX_SPEED = 100.0
MAX_YAW_RATE = 10.0


@dataclass(frozen=True)
class SaturationReport:
    """What the last allocation could not deliver; truthy when saturated."""

    saturated: bool = False
    demand: np.ndarray = field(default_factory=lambda: np.zeros(3))     # X N, Y N, N N m
    achieved: np.ndarray = field(default_factory=lambda: np.zeros(3))
    actuators: tuple = ()                                               # names at a limit

    def __bool__(self) -> bool:
        return self.saturated


@dataclass
class _ActuatorState:
    thrust: float = 0.0          # N, actual (thrusters, azimuths)
    angle: float = 0.0           # rad, actual (azimuths, rudders)
    command_thrust: float = 0.0  # what the allocator / a direct command asked last frame
    command_angle: float = 0.0
    force: tuple = (0.0, 0.0, 0.0)   # model-frame force this frame, N


def _finite(value, what: str, low: float, high: float) -> float:
    try:
        number = float(value)
    except (TypeError, ValueError):
        raise ShipSimError(f'{what} expects a number, got {value!r}.') from None
    if not math.isfinite(number) or number < low or number > high:
        raise ShipSimError(f'{what} expects a finite number in [{low:g}, {high:g}], got '
                           f'{value!r}.')
    return number


def _wrap(angle: float) -> float:
    return math.remainder(angle, 2.0 * math.pi)


class Vessel:
    """Actuators, autopilot and allocation of one simulated ship (module docstring)."""

    def __init__(self, config, hull, actuators: tuple[Actuator, ...]) -> None:
        self.hull = hull
        self.actuators = tuple(actuators)
        self._by_name = {a.name: a for a in self.actuators}
        self._com = np.asarray(hull.center_of_mass, float)
        self.mass = float(hull.total_mass)
        self.yaw_inertia = float(np.asarray(hull.inertia)[2, 2])
        self.geometry = hull_geometry(hull, float(config['density']))
        self.config = config
        self._direct_thrust: dict = {}
        self._direct_angle: dict = {}
        self._body_target: Optional[tuple] = None
        self._stopped = False
        self.last_saturation = SaturationReport()
        self.reset()

    # --- configuration ------------------------------------------------------------------------
    def coefficients(self, config=None) -> dict:
        """The manoeuvring coefficients in use (derived from the mesh unless overridden)."""
        cfg = self.config if config is None else config
        geo = self.geometry
        area = cfg['vessel.wetted_area'] or geo.wetted_area
        length = cfg['vessel.waterline_length'] or geo.waterline_length
        rho = float(cfg['density'])
        speeds = cfg['vessel.resistance_curve_speeds']
        forces = cfg['vessel.resistance_curve_forces']
        curve = check_curve(speeds, forces) if (len(speeds) or len(forces)) else None
        com_z = float(self._com[2])
        strip_z = geo.waterline_z - 0.5 * geo.strip_draft - com_z
        strip_coef = 0.5 * rho * float(cfg['vessel.crossflow_drag']) * geo.strip_draft * (
            geo.strip_width)
        wind_arm = self._windage_centroid()
        # linear hull derivatives (Clarke et al. 1983) from L, B, T, C_B, about midship
        beam, draft = geo.waterline_beam, geo.draft
        block = geo.volume / max(float(length) * beam * draft, 1e-300)
        clarke = clarke_derivatives(float(length), beam, draft, block)
        primed = tuple(float(cfg[name]) or value
                       for name, value in zip(DERIVATIVE_PARAMETERS, clarke))
        half = 0.5 * rho
        dimensional = (half * length ** 2 * primed[0], half * length ** 3 * primed[1],
                       half * length ** 3 * primed[2], half * length ** 4 * primed[3])
        return {
            'linear_derivatives': bool(cfg['vessel.linear_derivatives']),
            'block_coefficient': float(block), 'derivatives_clarke': clarke,
            'derivatives': primed, 'derivatives_dimensional': dimensional,
            'midship_x': float(np.mean(geo.strip_x)) - float(self._com[0]),
            'density': rho, 'wetted_area': float(area), 'waterline_length': float(length),
            'form_factor': float(cfg['vessel.form_factor']),
            'viscosity': float(cfg['vessel.kinematic_viscosity']),
            'surge_z': float(geo.waterline_z - 0.5 * geo.draft - com_z),
            'curve': curve,
            'strip_x': geo.strip_x - float(self._com[0]), 'strip_z': strip_z,
            'strip_coef': strip_coef, 'crossflow_drag': float(cfg['vessel.crossflow_drag']),
            'frontal_area': geo.frontal_area, 'lateral_area': geo.lateral_area,
            'wind_coef': (0.5 * float(cfg['vessel.air_density'])
                          * cfg['vessel.wind_coefficients'][0] * geo.frontal_area,
                          0.5 * float(cfg['vessel.air_density'])
                          * cfg['vessel.wind_coefficients'][1] * geo.lateral_area),
            'wind_arm': wind_arm,
        }

    def _windage_centroid(self) -> tuple:
        """Model x, z (relative to the COM) of the above-water lateral area's centroid."""
        if not hasattr(self, '_wind_arm'):
            hull, level = self.hull, self.geometry.waterline_z
            corners = np.asarray(hull.vertices, float)[np.asarray(hull.faces)]
            z = corners[:, :, 2]
            span = np.maximum(z.max(axis=1) - z.min(axis=1), 1e-300)
            dry = np.clip((z.max(axis=1) - level) / span, 0.0, 1.0)
            weight = np.asarray(hull.areas) * dry * np.abs(np.asarray(hull.normals)[:, 1])
            centroids = np.asarray(hull.centroids, float)
            total = float(weight.sum())
            if total > 0.0:
                x = float((weight * centroids[:, 0]).sum() / total) - float(self._com[0])
                zc = float((weight * np.maximum(centroids[:, 2], level)).sum() / total)
                self._wind_arm = (x, zc - float(self._com[2]))
            else:
                self._wind_arm = (0.0, 0.0)
        return self._wind_arm

    def roll_damping(self, config=None) -> dict:
        """Viscous roll damping -(b1 + b2 |p|) p of the hull without added mass (the
        hydrodynamics.model thesis; the linear model has its own, with added mass).

        ``hydrodynamics.roll_damping_method`` ikeda (the default): Ikeda's friction + lift (b1)
        and eddy (b2) parts from the hull form at the calm-water equilibrium
        (:mod:`ship_sim.seakeeping.ikeda`), at w_n = sqrt(C44 / I44), each replaced by the given
        one where that is non-zero; given: exactly b1 = 2 zeta sqrt(C44 I44) for zeta =
        ``hydrodynamics.roll_damping`` and b2 = ``hydrodynamics.roll_damping_quadratic``.  C44 =
        rho g V GM_T of the calm-water equilibrium, I44 the rigid roll inertia about the COM.
        given with both 0 needs no equilibrium; a hull with no positive C44 gets none from
        Ikeda (``note`` says so) and refuses a given zeta.
        """
        cfg = self.config if config is None else config
        method = cfg['hydrodynamics.roll_damping_method']
        zeta = float(cfg['hydrodynamics.roll_damping'])
        quadratic = float(cfg['hydrodynamics.roll_damping_quadratic'])
        out = {'method': method, 'linear': 0.0, 'quadratic': 0.0, 'damping_ratio': 0.0}
        if method == 'given' and zeta == 0.0 and quadratic == 0.0:
            return out
        key = tuple(float(cfg[name]) for name in (
            'hydrodynamics.roll_damping', 'hydrodynamics.roll_damping_quadratic',
            'hydrodynamics.ikeda_speed', 'density', 'gravity', 'ocean.sea_level',
            'vessel.kinematic_viscosity')) + (method,)   # all it depends on (live or not)
        cached = getattr(self, '_roll_damping', None)
        if cached is not None and cached[0] == key:
            return dict(cached[1])
        from ship_sim.seakeeping import ikeda
        form, eq = ikeda.calm_water_form(cfg, self.hull)
        stiffness = (float(cfg['density']) * float(cfg['gravity']) * eq.displaced_volume
                     * eq.gm_transverse)
        inertia = float(np.asarray(self.hull.inertia)[0, 0])
        if not stiffness > 0.0:
            sentence = (f"GM_T of ship.mesh '{cfg['ship.mesh']}' is {eq.gm_transverse:.3g} m")
            if zeta > 0.0:
                raise ParameterError('parameter hydrodynamics.roll_damping (a fraction of '
                                     'critical) needs a positive roll stiffness; '
                                     f'{sentence}.')
            if method == 'ikeda':
                out['note'] = (f'no viscous roll damping from the hull form: {sentence}, so '
                               'it has no roll natural frequency (only '
                               'hydrodynamics.roll_damping_quadratic applies).')
            out['quadratic'] = quadratic
            self._roll_damping = (key, dict(out))
            return out
        critical = 2.0 * math.sqrt(stiffness * inertia)
        omega = math.sqrt(stiffness / inertia)
        out.update(roll_stiffness=stiffness, roll_inertia=inertia, omega=omega,
                   critical=critical)
        if method == 'ikeda':
            parts = ikeda.configured_damping(cfg, form, omega)
            linear, quadratic = ikeda.with_overrides(parts, zeta * critical, quadratic)
            equivalent = 8.0 / (3.0 * math.pi) * quadratic * omega * parts.roll_amplitude
            out.update(linear=linear, quadratic=quadratic,
                       damping_ratio=(linear + equivalent) / critical,
                       ikeda=parts.as_dict(critical))
        else:
            out.update(linear=zeta * critical, quadratic=quadratic, damping_ratio=zeta)
        self._roll_damping = (key, dict(out))
        return out

    def pack(self, config, params: np.ndarray, model_axes: np.ndarray,
             roll_damping: bool = True) -> None:
        """Write the kernel's vessel parameters (:mod:`ship_sim.dynamics.kernel.vessel`);
        ``roll_damping`` False leaves the viscous roll damping to the linear model."""
        self.config = config
        c = self.coefficients(config)
        self._coef = c
        params[layout.PARAMS.span('model_axes')] = np.asarray(model_axes, float).reshape(-1)
        params[layout.P_SURGE_COEF] = 0.5 * c['density'] * c['wetted_area'] * (
            1.0 + c['form_factor'])
        params[layout.P_SURGE_LENGTH_NU] = c['waterline_length'] / c['viscosity']
        params[layout.P_SURGE_Z] = c['surge_z']
        speed_span = layout.PARAMS.span('curve_speed')
        force_span = layout.PARAMS.span('curve_force')
        params[speed_span] = 0.0
        params[force_span] = 0.0
        if c['curve'] is None:
            params[layout.P_CURVE_COUNT] = 0.0
        else:
            speeds, forces = c['curve']
            params[layout.P_CURVE_COUNT] = float(len(speeds))
            params[speed_span.start:speed_span.start + len(speeds)] = speeds
            params[force_span.start:force_span.start + len(forces)] = forces
        params[layout.PARAMS.span('strip_x')] = c['strip_x']
        params[layout.PARAMS.span('strip_coef')] = c['strip_coef']
        params[layout.PARAMS.span('strip_z')] = c['strip_z']
        params[layout.PARAMS.span('current')] = current_velocity(config)
        params[layout.PARAMS.span('wind')] = wind_velocity(config)
        params[layout.PARAMS.span('wind_coef')] = c['wind_coef']
        params[layout.PARAMS.span('wind_arm')] = c['wind_arm']
        params[layout.P_HULL_LINEAR_ON] = 1.0 if c['linear_derivatives'] else 0.0
        params[layout.PARAMS.span('hull_linear')] = c['derivatives_dimensional']
        params[layout.P_HULL_ARM] = c['midship_x']
        roll = self.roll_damping(config) if roll_damping else {'linear': 0.0, 'quadratic': 0.0}
        if roll.get('note') and getattr(self, '_roll_note', None) != roll['note']:
            self._roll_note = roll['note']
            logging.getLogger(__name__).warning(roll['note'])
        params[layout.PARAMS.span('roll_damping')] = (roll['linear'], roll['quadratic'])
        self._write_wrench(params)

    # --- the hydrodynamic model in numpy (feed-forward, reports, tests) ------------------------
    def surge_resistance(self, speed: float) -> float:
        """Surge resistance R(|speed|) through the water, N (>= 0)."""
        c = self._coef
        if c['curve'] is not None:
            return curve_resistance(speed, *c['curve'])
        return surge_resistance(speed, c['density'], c['wetted_area'], c['form_factor'],
                                c['waterline_length'], c['viscosity'])

    def crossflow(self, sway: float, yaw_rate: float) -> tuple[float, float]:
        """Cross-flow drag (Y N, N N m) at sway velocity and yaw rate through the water."""
        c = self._coef
        w = sway + c['strip_x'] * yaw_rate
        y = -c['strip_coef'] * np.abs(w) * w
        return float(y.sum()), float((c['strip_x'] * y).sum())

    def hull_lateral(self, surge: float, sway: float, yaw_rate: float) -> tuple[float, float]:
        """Sway force and yaw moment about the COM (N, N m) of the cross-flow drag plus the
        linear derivatives at (surge, sway, yaw rate) through the water (as the kernel)."""
        y, n = self.crossflow(sway, yaw_rate)
        c = self._coef
        if c['linear_derivatives']:
            speed = abs(surge)
            y_v, y_r, n_v, n_r = c['derivatives_dimensional']
            arm = c['midship_x']
            v_mid = sway + arm * yaw_rate
            y_lin = speed * (y_v * v_mid + y_r * yaw_rate)
            y += y_lin
            n += speed * (n_v * v_mid + n_r * yaw_rate) + arm * y_lin
        return y, n

    def _delivered(self, actuator: Actuator, setting: float, water, angle: float) -> float:
        """Thrust (N) of a thruster/azimuth at ``setting`` in the water velocity ``water``
        (body u, v through the water), its open-water curve if it has one."""
        if not actuator.open_water:
            return setting
        return actuator.delivered_thrust(setting, self._advance(actuator, water, angle),
                                         float(self.config['density']))

    @staticmethod
    def _advance(actuator: Actuator, water, angle: float) -> float:
        if actuator.kind == 'azimuth':
            along = math.cos(angle) * water[0] + math.sin(angle) * water[1]
        else:
            along = actuator.direction[0] * water[0] + actuator.direction[1] * water[1]
        return actuator.advance_speed(along)

    # --- state --------------------------------------------------------------------------------
    def reset(self) -> None:
        """Actuators at rest (zero thrust, initial angles), autopilot integrals zero."""
        self._states = {a.name: _ActuatorState(angle=a.initial_angle if a.kind == 'azimuth'
                                               else 0.0) for a in self.actuators}
        self._position_integral = np.zeros(2)
        self._heading_integral = 0.0
        self._velocity_integral = np.zeros(3)
        self._wrench = np.zeros(6)
        self._direct_thrust.clear()
        self._direct_angle.clear()
        self._body_target = None
        self._stopped = False
        self._held_heading = None
        # until the first target or command the ship keeps its start pose (taken at the
        # first update), so wind and current do not carry an idle ship away
        self._hold_start = True
        self._home = None
        self.last_saturation = SaturationReport()

    def snapshot(self) -> tuple:
        return ({k: _ActuatorState(**vars(v)) for k, v in self._states.items()},
                self._position_integral.copy(), self._heading_integral,
                self._velocity_integral.copy(), self._wrench.copy())

    def restore(self, snap: tuple) -> None:
        states, pos_i, head_i, vel_i, wrench = snap
        self._states = {k: _ActuatorState(**vars(v)) for k, v in states.items()}
        self._position_integral = pos_i.copy()
        self._heading_integral = head_i
        self._velocity_integral = vel_i.copy()
        self._wrench = wrench.copy()

    def actuator_state(self) -> dict:
        """name -> {thrust N, angle rad, command_thrust N, command_angle rad, force (3,) N}."""
        return {name: {'thrust': s.thrust, 'angle': s.angle,
                       'command_thrust': s.command_thrust, 'command_angle': s.command_angle,
                       'force': s.force}
                for name, s in self._states.items()}

    @property
    def wrench(self) -> np.ndarray:
        """The actuators' wrench of the last frame: model-frame force (3) and torque about
        the COM (3)."""
        return self._wrench.copy()

    # --- commands -----------------------------------------------------------------------------
    def _actuator(self, name: str, kinds: tuple) -> Actuator:
        actuator = self._by_name.get(name)
        if actuator is None or actuator.kind not in kinds:
            have = ', '.join(a.name for a in self.actuators if a.kind in kinds) or 'none'
            raise ShipSimError(f"actuator {name!r} is not a {' or '.join(kinds)} of this ship "
                               f'(have: {have}).')
        return actuator

    def command_thrust(self, name: str, newtons) -> None:
        """Direct thrust command (N) for a thruster or azimuth, until :meth:`clear_commands`."""
        a = self._actuator(name, ('thruster', 'azimuth'))
        value = _finite(newtons, f"thrust command for '{name}'", -a.max_reverse, a.max_forward)
        self._direct_thrust[name] = value
        self._stopped = False
        self._hold_start = False

    def command_azimuth(self, name: str, radians) -> None:
        """Direct azimuth angle command (rad, counter-clockwise from the bow)."""
        a = self._actuator(name, ('azimuth',))
        low, high = a.angle_range
        if a.full_circle:
            value = _wrap(_finite(radians, f"azimuth command for '{name}'", -1e3, 1e3))
        else:
            value = _finite(radians, f"azimuth command for '{name}'", low, high)
        self._direct_angle[name] = value
        self._stopped = False
        self._hold_start = False

    def command_rudder(self, name: str, radians) -> None:
        """Direct rudder angle command (rad; > 0 counter-clockwise seen from above)."""
        a = self._actuator(name, ('rudder',))
        low, high = a.angle_range
        self._direct_angle[name] = _finite(radians, f"rudder command for '{name}'", low, high)
        self._stopped = False
        self._hold_start = False

    def clear_commands(self, name: Optional[str] = None) -> None:
        """Drop the direct commands of ``name`` (None: of every actuator)."""
        if name is None:
            self._direct_thrust.clear()
            self._direct_angle.clear()
            return
        if name not in self._by_name:
            raise ShipSimError(f'actuator {name!r} is not an actuator of this ship.')
        self._direct_thrust.pop(name, None)
        self._direct_angle.pop(name, None)

    def set_body_velocity_target(self, surge, sway, yaw_rate) -> None:
        """Track surge, sway (m/s, body x bow, y port) and yaw rate (rad/s, counter-clockwise)."""
        target = (_finite(surge, 'surge velocity target', -MAX_SPEED, MAX_SPEED),
                  _finite(sway, 'sway velocity target', -MAX_SPEED, MAX_SPEED),
                  _finite(yaw_rate, 'yaw rate target', -MAX_YAW_RATE, MAX_YAW_RATE))
        if self._body_target is None:
            self._velocity_integral[:] = 0.0
        self._body_target = target
        self._stopped = False
        self._hold_start = False

    def clear_velocity_target(self) -> None:
        self._body_target = None
        self._velocity_integral[:] = 0.0

    @property
    def body_velocity_target(self) -> Optional[tuple]:
        return self._body_target

    def hold_station(self, sim) -> None:
        """Position and heading target := the current pose (velocity target dropped)."""
        state = sim.state
        self.clear_velocity_target()
        sim.set_target(position=state.position, velocity=(0.0, 0.0, 0.0),
                       yaw=_heading(state.rotation_matrix()))
        self._position_integral[:] = 0.0
        self._heading_integral = 0.0
        self._stopped = False

    def stop(self) -> None:
        """Zero demand and no direct commands until the next target or command."""
        self.clear_commands()
        self.clear_velocity_target()
        self._stopped = True
        self._hold_start = False

    def resume(self) -> None:
        """A new target arrived (Simulation.set_target): the autopilot acts again."""
        self._stopped = False
        self._held_heading = None
        self._hold_start = False

    @property
    def stopped(self) -> bool:
        return self._stopped

    # --- the frame update ---------------------------------------------------------------------
    def body_velocity(self, sim) -> tuple[float, float, float]:
        """(surge m/s, sway m/s, yaw rate rad/s) over ground, body (model) axes."""
        rot = sim.state.rotation_matrix()
        v = rot.T @ sim.state.velocity
        w = rot.T @ sim.state.angular_velocity
        return float(v[0]), float(v[1]), float(w[2])

    def update(self, sim, dt: float, params: np.ndarray) -> None:
        """Autopilot, allocation and actuator response for the next frame of ``dt`` s; writes
        the actuators' wrench into ``params`` (module docstring, steps 1-5)."""
        state = sim.state
        rot = state.rotation_matrix()
        heading = _heading(rot)
        u, v, r = self.body_velocity(sim)
        current = rot.T @ current_velocity(self.config)
        water = (u - float(current[0]), v - float(current[1]), r)   # through the water
        demand = self._demand(sim, rot, heading, (u, v, r), water, dt)
        commands = self._allocate(demand, water)
        self._respond(commands, water, dt)
        self._write_wrench(params)

    def _demand(self, sim, rot, heading, body, water, dt) -> Optional[np.ndarray]:
        """The autopilot's body wrench demand, or None when no autopilot target is active
        (the allocated actuators then idle and do not counter direct commands)."""
        if self._stopped:
            return None
        cfg = self.config
        u, v, r = body
        targets = sim.targets
        tau_v = float(cfg['vessel.velocity_time_constant'])
        if self._body_target is not None:
            return self._velocity_loop(self._body_target, body, water, dt, tau_v)
        position_set = targets.position is not None or (
            cfg['pid.enabled'] and (targets.velocity is None))
        if targets.velocity is not None and targets.position is None:
            vt = np.asarray(targets.velocity, float)
            c, s = math.cos(heading), math.sin(heading)
            surge_t, sway_t = c * vt[0] + s * vt[1], -s * vt[0] + c * vt[1]
            if self._held_heading is None:           # keep the heading it had when it began
                self._held_heading = heading
            yaw_torque = self._heading_loop(sim, heading, r, dt, self._held_heading)
            demand = self._velocity_loop((surge_t, sway_t, 0.0), body, water, dt, tau_v)
            demand[2] = yaw_torque
            return demand
        if not position_set:
            if not self._hold_start or self._direct_thrust or self._direct_angle:
                return None
            if self._home is None:                   # the start pose, kept until an input
                self._home = (sim.state.position.copy(), heading)
            return self._station(sim, heading, body, water, dt, self._home[0],
                                 (0.0, 0.0, 0.0), self._home[1])
        settings = control_settings(cfg, self.mass, self.yaw_inertia, targets)
        if settings.use_trajectory:
            target_p, target_v = trajectory_target(cfg['pid.trajectory_times'],
                                                   cfg['pid.trajectory_positions'], sim.time)
            if targets.velocity is not None:
                target_v = np.asarray(targets.velocity, float)
        else:
            target_p, target_v = settings.target_position, settings.target_velocity
        if not cfg['pid.enabled']:
            if self._held_heading is None:
                self._held_heading = heading
            return self._station(sim, heading, body, water, dt, target_p, target_v,
                                 self._held_heading)
        p = sim.state.position
        vel = sim.state.velocity
        error = np.asarray(target_p, float)[:2] - p[:2]
        c, s = math.cos(heading), math.sin(heading)
        # the thesis' PID (2.24) with the pid.* gains, in the horizontal plane
        kp, ki, kd = settings.kp[:2], settings.ki[:2], settings.kd[:2]
        if not self.last_saturation.saturated:              # anti-windup
            self._position_integral += error * dt
            limit = settings.integral_limit
            if limit > 0.0:
                self._position_integral = np.clip(self._position_integral, -limit, limit)
        force = kp * error + ki * self._position_integral + kd * (
            np.asarray(target_v, float)[:2] - vel[:2])
        demand = np.array([c * force[0] + s * force[1], -s * force[0] + c * force[1], 0.0])
        yaw_torque = self._heading_loop(sim, heading, r, dt)
        demand[2] = (yaw_torque if yaw_torque is not None
                     else self._velocity_loop((0.0, 0.0, 0.0), body, water, dt, tau_v)[2])
        return demand

    def _station(self, sim, heading, body, water, dt, target_p, target_v,
                 held_heading) -> np.ndarray:
        """Station keeping: a speed towards the target the ship can still stop from
        (v = min(w d, sqrt(2 a d)), a half the weakest braking the actuators give), tracked
        by the velocity loop, the heading held at ``held_heading`` (or the targeted one)."""
        cfg = self.config
        error = np.asarray(target_p, float)[:2] - sim.state.position[:2]
        c, s = math.cos(heading), math.sin(heading)
        omega = 2.0 * math.pi / float(cfg['vessel.station_period'])
        distance = float(np.hypot(*error))
        speed = min(omega * distance, math.sqrt(2.0 * self._braking() * distance))
        wanted = np.asarray(target_v, float)[:2] + (
            error * (speed / distance) if distance > 0.0 else 0.0)
        demand = self._velocity_loop((c * wanted[0] + s * wanted[1],
                                      -s * wanted[0] + c * wanted[1], 0.0),
                                     body, water, dt, float(cfg['vessel.velocity_time_constant']))
        demand[2] = self._heading_loop(sim, heading, body[2], dt, held_heading)
        return demand

    def _braking(self) -> float:
        """Half the smallest deceleration the actuators give ahead, astern or sideways, m/s^2
        (rudders not counted)."""
        if not hasattr(self, '_brake'):
            capacity = []
            for axis in (0, 1):
                for sign in (1.0, -1.0):
                    total = 0.0
                    for a in self.actuators:
                        if a.kind == 'thruster':
                            along = sign * a.direction[axis]
                            total += along * (a.max_forward if along > 0 else -a.max_reverse)
                        elif a.kind == 'azimuth':
                            total += a.max_forward
                    capacity.append(max(total, 0.0))
            self._brake = 0.5 * max(min(capacity), 1e-9) / self.mass
        return self._brake

    def _heading_loop(self, sim, heading, r, dt, default=None) -> Optional[float]:
        """Heading PID torque, or None when no heading is to be held (``default``: the
        heading to hold when none is targeted)."""
        cfg = self.config
        targets = sim.targets
        if not (cfg['pid.heading.enabled'] or targets.yaw is not None or default is not None):
            return None
        if targets.yaw is not None:
            target = targets.yaw
        elif cfg['pid.heading.enabled'] or default is None:
            target = cfg['pid.heading.target']
        else:
            target = default
        error = _wrap(float(target) - heading)
        if cfg['pid.heading.enabled']:
            settings = control_settings(cfg, self.mass, self.yaw_inertia, targets)
            kp, ki, kd = settings.heading_kp, settings.heading_ki, settings.heading_kd
        else:
            omega = 2.0 * math.pi / float(cfg['vessel.station_period'])
            kp, ki, kd = self.yaw_inertia * omega * omega, 0.0, 2.0 * self.yaw_inertia * omega
        if not self.last_saturation.saturated:
            self._heading_integral += error * dt
        return kp * error + ki * self._heading_integral - kd * r

    def _velocity_loop(self, target, body, water, dt, tau_v) -> np.ndarray:
        """Velocity loop with the resistance at the target as feed-forward."""
        target = np.asarray(target, float)
        error = target - np.asarray(body, float)
        if not self.last_saturation.saturated:
            self._velocity_integral += error * dt
        inertia = np.array([self.mass, self.mass, self.yaw_inertia])
        # feed-forward: the resistance at the target velocity through the water
        relative_u = target[0] - (body[0] - water[0])
        relative_v = target[1] - (body[1] - water[1])
        ff_x = math.copysign(self.surge_resistance(relative_u), relative_u)
        ff_y, ff_n = self.hull_lateral(relative_u, relative_v, target[2])
        feed = np.array([ff_x, -ff_y, -ff_n])
        return feed + inertia * (error / tau_v + self._velocity_integral / (4.0 * tau_v ** 2))

    def _inflow(self, rudder: Actuator, water) -> tuple[float, float]:
        """(axial, lateral) water speed seen by a rudder, m/s (slipstream if it has one)."""
        u = water[0]
        # the sway velocity at the rudder, v + x_R r (it sees the stern's drift in a turn)
        lateral = water[1] + (rudder.position[0] - float(self._com[0])) * water[2]
        if rudder.propeller:
            prop = self._by_name[rudder.propeller]
            state = self._states[prop.name]
            thrust = self._delivered(prop, state.thrust, water, state.angle)
            if prop.diameter > 0.0 and thrust > 0.0 and u >= 0.0:
                rho = float(self.config['density'])
                u = math.sqrt(u * u + 8.0 * thrust / (rho * math.pi * prop.diameter ** 2))
        return u, lateral

    def _rudder_force(self, rudder: Actuator, angle: float, water) -> tuple[float, float]:
        """(X, Y) model-frame rudder force at ``angle`` in the current inflow, N."""
        axial, lateral = self._inflow(rudder, water)
        speed2 = axial * axial + lateral * lateral
        if speed2 == 0.0:
            return 0.0, 0.0
        beta = math.atan2(lateral, axial)           # direction the flow comes from
        alpha = _wrap(angle - beta)
        q = 0.5 * float(self.config['density']) * rudder.area * speed2
        lift = q * rudder.lift_coefficient(alpha)
        drag = q * rudder.drag_coefficient(alpha)
        # lift perpendicular to the flow (+90 deg from its direction), drag along it
        return (-lift * math.sin(beta) - drag * math.cos(beta),
                lift * math.cos(beta) - drag * math.sin(beta))

    def _allocate(self, demand, water) -> dict:
        """Commands (thrust N, angle rad) per actuator for the demand."""
        variables = []
        fixed = np.zeros(3)
        commands = {}
        for a in self.actuators:
            st = self._states[a.name]
            pos = np.asarray(a.position) - self._com
            if a.kind == 'thruster':
                col = alloc.column(pos, a.direction)
                if a.name in self._direct_thrust:
                    thrust = self._direct_thrust[a.name]
                    fixed += col * self._delivered(a, thrust, water, 0.0)
                    commands[a.name] = (thrust, 0.0)
                else:                   # the variable is the delivered thrust
                    variables.append(alloc.Variable(
                        a.name, 'thrust', col, -a.max_reverse,
                        self._delivered(a, a.max_forward, water, 0.0)))
            elif a.kind == 'azimuth':
                has_t, has_a = a.name in self._direct_thrust, a.name in self._direct_angle
                angle = self._direct_angle.get(a.name, st.angle)
                col = alloc.column(pos, (math.cos(angle), math.sin(angle)))
                top = self._delivered(a, a.max_forward, water, angle)
                if has_t:
                    thrust = self._direct_thrust[a.name]
                    fixed += col * self._delivered(a, thrust, water, angle)
                    commands[a.name] = (thrust, angle)
                elif has_a:
                    variables.append(alloc.Variable(a.name, 'thrust', col, -a.max_reverse,
                                                    top))
                else:
                    for comp, direction in (('x', (1.0, 0.0)), ('y', (0.0, 1.0))):
                        variables.append(alloc.Variable(a.name, comp,
                                                        alloc.column(pos, direction),
                                                        -top, top))
            else:                                       # rudder
                if a.name in self._direct_angle:
                    angle = self._direct_angle[a.name]
                    fx, fy = self._rudder_force(a, angle, water)
                    fixed += alloc.column(pos, (1.0, 0.0)) * fx + alloc.column(
                        pos, (0.0, 1.0)) * fy
                    commands[a.name] = (0.0, angle)
                else:
                    limit = abs(self._rudder_force(a, a.angle_range[1], water)[1])
                    variables.append(alloc.Variable(a.name, 'side',
                                                    alloc.column(pos, (0.0, 1.0)),
                                                    -limit, limit))
        if demand is None:                 # no autopilot: the allocated actuators idle
            idle = [alloc.Variable(v.actuator, v.component, v.column, 0.0, 0.0)
                    for v in variables]
            result = alloc.solve(idle, np.zeros(3), 1.0)
            demand = fixed
        else:
            result = alloc.solve(variables, np.asarray(demand, float) - fixed,
                                 max(self.geometry.length_overall, 1e-9))
        for a in self.actuators:
            if a.name in commands:
                continue
            if a.kind == 'thruster':
                commands[a.name] = (self._setting(a, result.values[(a.name, 'thrust')],
                                                  water, 0.0), 0.0)
            elif a.kind == 'azimuth':
                if (a.name, 'thrust') in result.values:
                    angle = self._direct_angle[a.name]
                    commands[a.name] = (self._setting(a, result.values[(a.name, 'thrust')],
                                                      water, angle), angle)
                else:
                    fx, fy = result.values[(a.name, 'x')], result.values[(a.name, 'y')]
                    magnitude = math.hypot(fx, fy)
                    angle = (math.atan2(fy, fx) if magnitude > 1e-9 * max(a.max_forward, 1.0)
                             else self._states[a.name].angle)
                    low, high = a.angle_range
                    if not a.full_circle:
                        angle = min(max(angle, low), high)
                    commands[a.name] = (min(self._setting(a, magnitude, water, angle),
                                            a.max_forward), angle)
            else:
                commands[a.name] = (0.0, self._rudder_angle(a, result.values[(a.name, 'side')],
                                                            water))
        self.last_saturation = SaturationReport(
            saturated=result.saturated, demand=np.asarray(demand, float).copy(),
            achieved=result.achieved + fixed, actuators=result.at_limit)
        return commands

    def _setting(self, actuator: Actuator, thrust: float, water, angle: float) -> float:
        """The thrust setting (N at J = 0) that delivers ``thrust`` now."""
        if not actuator.open_water:
            return thrust
        return min(actuator.setting_for(thrust, self._advance(actuator, water, angle),
                                        float(self.config['density'])), actuator.max_forward)

    def _rudder_angle(self, rudder: Actuator, side: float, water) -> float:
        """The rudder angle giving side force ``side`` (linear part of the lift curve)."""
        axial, lateral = self._inflow(rudder, water)
        q = 0.5 * float(self.config['density']) * rudder.area * (axial ** 2 + lateral ** 2)
        if q <= 0.0:
            return 0.0
        alpha = side / (q * rudder.lift_slope())
        alpha = min(max(alpha, -rudder.stall_angle), rudder.stall_angle)
        beta = math.atan2(lateral, axial) if axial > 0.0 else 0.0
        low, high = rudder.angle_range
        return min(max(alpha + beta, low), high)

    def _respond(self, commands: dict, water, dt: float) -> None:
        """First-order thrust, rate-limited angles, forces of the frame (model frame)."""
        wrench = np.zeros(6)
        for a in self.actuators:
            st = self._states[a.name]
            thrust_cmd, angle_cmd = commands[a.name]
            st.command_thrust, st.command_angle = thrust_cmd, angle_cmd
            if a.kind in ('azimuth', 'rudder'):
                step = angle_cmd - st.angle
                if a.kind == 'azimuth' and a.full_circle:
                    step = _wrap(step)
                if a.rate_limit > 0.0:
                    step = min(max(step, -a.rate_limit * dt), a.rate_limit * dt)
                st.angle = st.angle + step
                if a.kind == 'azimuth' and a.full_circle:
                    st.angle = _wrap(st.angle)
            if a.kind == 'rudder':
                fx, fy = self._rudder_force(a, st.angle, water)
                force = np.array([fx, fy, 0.0])
            else:
                start = st.thrust
                if a.time_constant > 0.0:
                    decay = math.exp(-dt / a.time_constant)
                    st.thrust = thrust_cmd + (start - thrust_cmd) * decay
                    # the frame's mean thrust of the exact first-order response
                    mean = thrust_cmd + (start - thrust_cmd) * (1.0 - decay) * (
                        a.time_constant / dt)
                else:
                    st.thrust = mean = thrust_cmd
                if a.kind == 'thruster':
                    direction = np.asarray(a.direction)
                else:
                    direction = np.array([math.cos(st.angle), math.sin(st.angle), 0.0])
                # the setting's thrust at this advance ratio (open-water curve)
                force = self._delivered(a, mean, water, st.angle) * direction
            st.force = tuple(float(f) for f in force)
            arm = np.asarray(a.position) - self._com
            wrench[:3] += force
            wrench[3:] += np.cross(arm, force)
        self._wrench = wrench

    def _write_wrench(self, params: np.ndarray) -> None:
        params[layout.PARAMS.span('thrust_force')] = self._wrench[:3]
        params[layout.PARAMS.span('thrust_torque')] = self._wrench[3:]


def _heading(rot: np.ndarray) -> float:
    """Yaw of the model x (bow) axis, counter-clockwise from +x, rad."""
    return math.atan2(float(rot[1, 0]), float(rot[0, 0]))


def vessel_for(config, hull) -> Optional[Vessel]:
    """The :class:`Vessel` of the configuration's effective ``control.mode`` (None: force).

    ``vessel.actuators`` '' takes the builtin hull's defaults (none for a mesh file);
    ``auto`` is ``actuators`` exactly when the ship has actuators.
    """
    from ship_sim.hull.builtin import builtin_actuators
    mode = config['control.mode']
    if mode == 'force':
        return None
    text = config['vessel.actuators']
    vertices = np.asarray(hull.vertices, float)
    box = (vertices.min(axis=0), vertices.max(axis=0))
    if text.strip() == '':
        entries = builtin_actuators(config['ship.mesh'], box, float(hull.total_mass))
    else:
        entries = text
    actuators = parse_actuators(entries, box)
    if not actuators and mode == 'auto':
        logging.getLogger(__name__).info(
            "control.mode 'auto': ship.mesh '%s' has no actuators (vessel.actuators), so the "
            "ship runs in 'force' mode, the thesis' PID force at the centre of mass.",
            config['ship.mesh'])
        return None
    return Vessel(config, hull, actuators)
