"""The rigid ship on the ocean: the Python API everything else uses (thesis chapter 2).

:class:`Simulation` builds the hull (:func:`ship_sim.hull.loading.load_hull`) and the ocean
(:class:`ship_sim.ocean.surface.OceanSurface`) from a :class:`~ship_sim.config.Config` unless they
are given, and advances frames with ONE compiled call each (:func:`ship_sim.dynamics.kernel.
advance_frame`: all solver sub-steps x all triangles).  Per frame the ocean is evaluated once
(:meth:`OceanSurface.frame_grids <ship_sim.ocean.surface.OceanSurface.frame_grids>` at the
frame's end, shared by every simulation on the same sea in this process); the end grids of
frame k are the start grids of frame k + 1 and the kernel interpolates between them at every
sub-step's own time.

Frames: body frame = model frame translated to the centre of mass (x bow, y port, z up);
positions, velocities, angular velocities, force and torque are world (ENU) quantities.
Simulation time = frame / ``solver.frame_rate``.
"""
from __future__ import annotations

from dataclasses import dataclass, replace
import logging
import math
from typing import Optional

import numpy as np
from scipy.spatial.transform import Rotation

from ship_sim.config import Config, PARAMETERS_BY_NAME
from ship_sim.dynamics import guard
from ship_sim.dynamics import integrators
from ship_sim.dynamics import kernel
from ship_sim.dynamics import layout
from ship_sim.dynamics.control import control_settings, Targets
from ship_sim.dynamics.layout import OUT, PARAMS, STATE, TRIANGLE, VERTEX
from ship_sim.errors import InstabilityError, MeshError, ParameterError
from ship_sim.geometry import rotation
from ship_sim.hull.equilibrium import solve_equilibrium
from ship_sim.hull.loading import Hull, load_hull
from ship_sim.ocean import pressure
from ship_sim.ocean.shared import shared_surface
from ship_sim.ocean.surface import OceanSurface
from ship_sim.seakeeping import timedomain
from ship_sim.vessel.model import vessel_for


@dataclass(frozen=True)
class ShipState:
    """The ship at one frame (SI units, world frame ENU unless stated)."""

    time: float                   # s, simulation time = frame / solver.frame_rate
    frame: int
    position: np.ndarray          # (3,) centre of mass, m
    orientation: np.ndarray       # (4,) unit quaternion x, y, z, w (body -> world)
    velocity: np.ndarray          # (3,) COM velocity, m/s
    angular_velocity: np.ndarray  # (3,) rad/s
    force: np.ndarray             # (3,) hydrostatic (pressure) force on the hull, N
    torque: np.ndarray            # (3,) hydrostatic torque about the COM, N m
    angular_momentum: np.ndarray  # (3,) about the COM, kg m^2/s
    wetted_area: float            # m^2 of hull under water (wet triangles / clipped pieces)
    pid_integral: np.ndarray      # (3,) PID error integral, m s

    def rotation_matrix(self) -> np.ndarray:
        """Body -> world rotation (3, 3)."""
        return rotation.rotation_matrix(self.orientation)


@dataclass(frozen=True)
class _Snapshot:
    state: np.ndarray
    frame: int
    grids: tuple
    ship_state: ShipState
    vessel: object = None          # the vessel's actuator and autopilot state (or None)


def _quat_multiply(a: np.ndarray, b: np.ndarray) -> np.ndarray:
    return np.array(rotation.quat_multiply(*a, *b))


def _vector(value, name: str, length: int = 3) -> np.ndarray:
    try:
        array = np.asarray(value, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        raise ParameterError(f'{name} expects {length} numbers, got {value!r}.') from None
    if array.size != length or not np.all(np.isfinite(array)):
        raise ParameterError(f'{name} expects {length} finite numbers, got {value!r}.')
    return array


class Simulation:
    """A rigid hull on the FFT ocean, advanced frame by frame (see the module docstring)."""

    def __init__(self, config: Config, hull: Optional[Hull] = None,
                 ocean: Optional[OceanSurface] = None,
                 hydrodynamics: Optional[timedomain.LinearModel] = None) -> None:
        self.config = config
        self.hull = load_hull(config) if hull is None else hull
        # ships on the same sea in one process share one surface (computed once per frame)
        self.ocean = shared_surface(config) if ocean is None else ocean
        self._targets = Targets()
        self._equilibrium_pose = None
        self._prepare_hull()
        # control.mode actuators: thrusters, rudders, allocation, resistance (ship_sim/vessel/)
        self.vessel = vessel_for(config, self.hull)
        # hydrodynamics.model linear: the database's Cummins model (or ``hydrodynamics``, a
        # ready LinearModel); None runs the thesis' model, hydrodynamics_note says why
        self._hydro, self.hydrodynamics_note = timedomain.for_simulation(
            config, self.hull, self.ocean, hydrodynamics)
        # hydrodynamics.froude_krylov nonlinear: the incident pressure's depth levels
        self._pressure = None
        if config['hydrodynamics.froude_krylov'] == 'nonlinear':
            if self._hydro is None:
                self.hydrodynamics_note = ' '.join(filter(None, (
                    self.hydrodynamics_note, 'hydrodynamics.froude_krylov nonlinear has no '
                    'effect: it needs hydrodynamics.model linear (running thesis).')))
            else:
                self._pressure = pressure.PressureLevels(
                    self.ocean, float(config['solver.frame_rate']),
                    pressure.hull_reach(self.hull.vertices, self.hull.center_of_mass))
        if self.hydrodynamics_note:
            logging.getLogger(__name__).info(self.hydrodynamics_note)
        self._configure()
        self.reset()

    # --- set-up -----------------------------------------------------------------------------
    def _prepare_hull(self) -> None:
        """Principal-frame triangle table for the kernel (thesis 2.1: r_a,init = c_a - p_cm)."""
        hull = self.hull
        if not hull.total_mass > 0.0:
            raise ParameterError(f"parameter 'ship.mass' expects a positive mass, got "
                                 f'{hull.total_mass:g}.')
        moments, axes = np.linalg.eigh(np.asarray(hull.inertia, float))
        if not moments[0] > 1e-12 * max(moments[2], 1e-300):
            raise MeshError(f"hull '{hull.name}' has a singular inertia tensor (a flat or "
                            'degenerate mesh); a closed 3-D hull was expected.')
        if np.linalg.det(axes) < 0.0:
            axes[:, 2] = -axes[:, 2]
        self._axes = axes                                  # model coords = axes @ principal
        self._axes_quat = Rotation.from_matrix(axes).as_quat()
        self._axes_quat_conj = self._axes_quat * np.array([-1.0, -1.0, -1.0, 1.0])
        com = np.asarray(hull.center_of_mass, float)
        # Triangles sorted bottom to top (model z): the kernel's "certainly dry" test then
        # splits the table into two runs and its branch is predictable.  Sums only reorder.
        order = np.argsort(np.asarray(hull.centroids, float)[:, 2], kind='stable')
        r = (np.asarray(hull.centroids, float)[order] - com) @ axes   # principal frame
        n = np.asarray(hull.normals, float)[order] @ axes
        area = np.asarray(hull.areas, float)[order]
        faces = np.asarray(hull.faces)[order]
        corners = (np.asarray(hull.vertices, float)[faces] - com) @ axes   # (F, 3, 3)
        tri = np.zeros((len(area), layout.TRI_COLS))
        tri[:, TRIANGLE.span('r')] = r
        tri[:, TRIANGLE.span('an')] = area[:, None] * n
        tri[:, TRIANGLE.span('am')] = area[:, None] * np.cross(r, n)
        tri[:, layout.T_AREA] = area
        tri[:, layout.T_RADIUS] = np.linalg.norm(corners - r[:, None, :], axis=2).max(axis=1)
        tri[:, TRIANGLE.span('n')] = n
        up = axes[2, :]                                    # model z axis, principal coords
        height = r @ up                                    # sorted ascending (see above)
        tri[:, layout.T_KEY_CENTROID] = height
        lowest = height - tri[:, layout.T_RADIUS]
        tri[:, layout.T_KEY_LOWEST] = np.minimum.accumulate(lowest[::-1])[::-1]
        self._up = up
        self._reach = float(np.max(np.linalg.norm(
            corners - (corners @ up)[:, :, None] * up, axis=2)))
        self._tri = np.ascontiguousarray(tri)
        verts = np.zeros((len(area), layout.VERTEX_COLS))
        verts[:, :9] = corners.reshape(-1, 9)              # corner0, corner1, corner2
        # the 'level' waterline's torque term [n]x M, M = A/12 sum_i d_i d_i^T (the second
        # moment of the triangle about its centroid, d_i = corner - centroid)
        offsets = corners - r[:, None, :]
        second = area[:, None, None] / 12.0 * np.einsum('fia,fib->fab', offsets, offsets)
        cross = np.zeros((len(area), 3, 3))
        cross[:, 0, 1], cross[:, 0, 2], cross[:, 1, 2] = -n[:, 2], n[:, 1], -n[:, 0]
        cross[:, 1, 0], cross[:, 2, 0], cross[:, 2, 1] = n[:, 2], -n[:, 1], n[:, 0]
        verts[:, VERTEX.span('level_moment')] = (cross @ second).reshape(-1, 9)
        verts[:, VERTEX.span('level_moment_sum')] = np.cumsum((cross @ second).reshape(-1, 9),
                                                              axis=0)
        verts[:, layout.V_RADIUS_PREFIX] = np.maximum.accumulate(tri[:, layout.T_RADIUS])
        an = tri[:, TRIANGLE.span('an')]
        am = tri[:, TRIANGLE.span('am')]
        verts[:, VERTEX.span('an_sum')] = np.cumsum(an, axis=0)
        verts[:, VERTEX.span('an_r_sum')] = np.cumsum(
            np.einsum('fa,fb->fab', an, r).reshape(-1, 9), axis=0)
        verts[:, VERTEX.span('am_sum')] = np.cumsum(am, axis=0)
        verts[:, VERTEX.span('am_r_sum')] = np.cumsum(
            np.einsum('fa,fb->fab', am, r).reshape(-1, 9), axis=0)
        verts[:, layout.V_AREA_SUM] = np.cumsum(area)
        self._verts = np.ascontiguousarray(verts)
        # solver.precision float32's structure-of-arrays copies (built once per hull)
        self._tables = kernel.forces.precision_tables(self._tri, self._verts)
        self._moments = moments
        self._first_moment = (np.asarray(hull.masses, float)[order, None] * r).sum(axis=0)
        self._bow = axes[0, :].copy()                      # model x axis, principal coords
        flat = corners.reshape(-1, 3)
        self._box = (0.5 * (flat.max(axis=0) + flat.min(axis=0)),
                     0.5 * (flat.max(axis=0) - flat.min(axis=0)))

    def _configure(self) -> None:
        """Pack the live parameters (solver, forces, controller) for the kernel."""
        cfg = self.config
        method = integrators.canonical_method(cfg['solver.method'])
        mass = float(self.hull.total_mass)
        yaw_inertia = float(np.asarray(self.hull.inertia)[2, 2])
        ctl = control_settings(cfg, mass, yaw_inertia, self._targets)
        self.frame_rate = float(cfg['solver.frame_rate'])
        substeps = int(cfg['solver.substeps'])
        rotation_mode = layout.ROTATION_MODES[cfg['solver.rotation']]
        # merging neighbouring half drifts is exact only for the thesis' frozen-omega drift
        # with no trapezoid-integrated heading error
        merge = rotation_mode == layout.ROTATION_THESIS and ctl.heading_ki == 0.0
        self._drift_coef, self._kick_coef = integrators.stage_coefficients(method, merge)
        p = np.zeros(layout.PARAM_SIZE)
        p[layout.P_DENSITY] = cfg['density']
        p[layout.P_GRAVITY] = cfg['gravity']
        p[layout.P_SEA_LEVEL] = self.ocean.sea_level
        p[layout.P_STEP] = 1.0 / (self.frame_rate * substeps)
        p[layout.P_CELL] = self.ocean.cell_size
        p[layout.P_MASS] = mass
        p[PARAMS.span('inv_inertia')] = 1.0 / self._moments
        p[PARAMS.span('inertia')] = self._moments
        p[PARAMS.span('first_moment')] = self._first_moment
        p[PARAMS.span('bow')] = self._bow
        p[PARAMS.span('kp')] = ctl.kp
        p[PARAMS.span('ki')] = ctl.ki
        p[PARAMS.span('kd')] = ctl.kd
        p[PARAMS.span('target_pos')] = ctl.target_position
        p[PARAMS.span('target_vel')] = ctl.target_velocity
        p[layout.P_INTEGRAL_LIMIT] = ctl.integral_limit
        p[layout.P_HEADING_KP] = ctl.heading_kp
        p[layout.P_HEADING_KI] = ctl.heading_ki
        p[layout.P_HEADING_KD] = ctl.heading_kd
        p[layout.P_HEADING_TARGET] = ctl.heading_target
        p[layout.P_ANGULAR_DAMPING] = ctl.angular_damping
        p[layout.P_LINEAR_DAMPING] = ctl.linear_damping
        p[PARAMS.span('box_center')] = self._box[0]
        p[PARAMS.span('box_half')] = self._box[1]
        p[PARAMS.span('up')] = self._up
        p[layout.P_REACH] = self._reach
        if self.vessel is not None:
            # the autopilot acts through the actuators (once per frame), not as the PID force
            for name in ('kp', 'ki', 'kd'):
                p[PARAMS.span(name)] = 0.0
            p[layout.P_HEADING_KP] = p[layout.P_HEADING_KI] = p[layout.P_HEADING_KD] = 0.0
            # viscous roll damping here only when the linear model does not apply its own
            self.vessel.pack(cfg, p, self._axes, roll_damping=self._hydro is None)
        if hasattr(self, '_params'):
            p[layout.P_GRID_T0] = self._params[layout.P_GRID_T0]
            p[layout.P_GRID_T1] = self._params[layout.P_GRID_T1]
            p[layout.P_ZMAX] = self._params[layout.P_ZMAX]
        self._params = p
        modes = np.zeros(layout.MODE_SIZE, dtype=np.int64)
        modes[layout.M_SUBSTEPS] = substeps
        modes[layout.M_ROTATION] = rotation_mode
        modes[layout.M_HYDRO] = layout.HYDRO_METHODS[cfg['hydrostatics.method']]
        if (modes[layout.M_HYDRO] == layout.HYDRO_CLIPPED
                and cfg['hydrostatics.waterline'] == 'level'):
            modes[layout.M_HYDRO] = layout.HYDRO_LEVEL
        modes[layout.M_FLAT] = 1 if self.ocean.is_flat else 0
        modes[layout.M_TRAJECTORY] = 1 if ctl.use_trajectory else 0
        modes[layout.M_FIXED_VELOCITY] = 1 if ctl.fixed_velocity else 0
        modes[layout.M_VESSEL] = 0 if self.vessel is None else 1
        modes[layout.M_PRECISION] = layout.PRECISIONS[cfg['solver.precision']]
        if self._hydro is not None:     # Cummins (ship_sim/dynamics/kernel/radiation.py)
            self._params = self._hydro.extend_params(p, cfg, self._axes, mass, self._moments,
                                                     self._kick_coef)
            modes[layout.M_HYDRODYNAMICS] = layout.HYDRODYNAMICS_LINEAR
            modes[layout.M_FLAT] = 1    # the mesh integral: the still-water pressure only
        if self._pressure is not None:  # ... or the incident one (kernel/froude_krylov.py)
            modes[layout.M_FROUDE_KRYLOV] = layout.FROUDE_KRYLOV_NONLINEAR
            self._params[layout.P_WAVE_DEPTH] = self.ocean.depth
        self._modes = modes
        self._key_times = ctl.trajectory_times
        self._key_pos = ctl.trajectory_positions
        self._limits = guard.limits_for(cfg, self.hull, self.ocean.sea_level)

    def _grids(self, frame: int) -> tuple:
        """(eta, rate) of the ocean at frame ``frame``, excluding sea level (flat: tiny zero
        grids); shared with the other simulations on this ocean (ship_sim/ocean/frames.py)."""
        return self.ocean.frame_grids(self.frame_rate).grids(frame)

    def _initial_pose(self) -> tuple[np.ndarray, np.ndarray]:
        cfg = self.config
        position = np.array(cfg['ship.initial_position'], dtype=float)
        orientation = Rotation.from_euler('xyz', cfg['ship.initial_orientation']).as_quat()
        if cfg['ship.start_at_equilibrium']:
            if self._equilibrium_pose is None:
                report = solve_equilibrium(cfg, self.hull)
                self._equilibrium_pose = (np.array(report.position, float),
                                          np.array(report.orientation, float))
            position, orientation = (a.copy() for a in self._equilibrium_pose)
        return position, orientation

    # --- state conversion -------------------------------------------------------------------
    def _set_pose(self, position, orientation, velocity, angular_velocity) -> None:
        s = self._state
        s[STATE.span('pos')] = position
        quat = np.asarray(orientation, float)
        quat = quat / np.linalg.norm(quat)
        s[STATE.span('quat')] = _quat_multiply(quat, self._axes_quat)
        s[STATE.span('vel')] = velocity
        omega = np.asarray(angular_velocity, float)
        s[STATE.span('omega')] = omega
        # scipy's matrix, as the trajectories always had it (their angular momentum's bits)
        rot = Rotation.from_quat(s[STATE.span('quat')]).as_matrix()
        s[STATE.span('momentum')] = rot @ (self._moments * (rot.T @ omega))

    def _make_state(self, force: np.ndarray, torque: np.ndarray, wet: float) -> ShipState:
        s = self._state
        quat = _quat_multiply(s[STATE.span('quat')], self._axes_quat_conj)
        quat /= np.linalg.norm(quat)
        return ShipState(
            time=self._frame / self.frame_rate, frame=self._frame,
            position=s[STATE.span('pos')].copy(), orientation=quat,
            velocity=s[STATE.span('vel')].copy(),
            angular_velocity=s[STATE.span('omega')].copy(),
            force=np.array(force, float), torque=np.array(torque, float),
            angular_momentum=s[STATE.span('momentum')].copy(),
            wetted_area=float(wet),
            pid_integral=s[STATE.span('integral')].copy())

    def _evaluate_forces(self) -> ShipState:
        """Hydrostatic force/torque at the current pose and time (no motion)."""
        p = self._params.copy()
        p[layout.P_GRID_T0] = self._grid_time
        p[layout.P_GRID_T1] = self._grid_time + 1.0
        p[layout.P_ZMAX] = self._outside_bound()
        eta, rate = self._kernel_grids(self._grid)
        out = np.zeros(layout.OUT_SIZE)
        self._state[layout.S_TIME] = self._grid_time
        if self._pressure is not None:
            levels = self._pressure.levels(self._frame)
            kernel.froude_krylov_world(self._state, self._tri, self._verts, p, eta, rate, eta,
                                       rate, levels, levels, self._pressure.level_z, out)
        else:
            kernel.hydrostatic_world(self._state, self._tri, self._verts, p, self._modes,
                                     eta, rate, eta, rate, out)
        return self._make_state(out[OUT.span('force')],
                                out[OUT.span('torque')], out[layout.O_WET_AREA])

    def _outside_bound(self) -> float:
        """Surface bound for triangles outside the kernel's ocean window (kernel/window.py).

        The window under the hull carries its own tight bound; outside it (a hull moving
        faster than the window's margin) nothing is assumed in a wavy sea.
        """
        flat = self.ocean.is_flat or self._hydro is not None
        return self.ocean.sea_level if flat else math.inf

    def _kernel_grids(self, grids: tuple) -> tuple:
        """The grids the kernel integrates the pressure on: still water under the linear
        model (the waves enter as its excitation, not counted twice), the incident surface
        with ``hydrodynamics.froude_krylov: nonlinear`` (the excitation then diffraction only)."""
        if self._hydro is None or self._pressure is not None:
            return grids
        zero = np.zeros((1, 1))
        return zero, zero

    # --- public API -------------------------------------------------------------------------
    @property
    def time(self) -> float:
        """Simulation time of the current frame, s."""
        return self._frame / self.frame_rate

    @property
    def frame(self) -> int:
        return self._frame

    @property
    def hydrodynamics(self) -> Optional[timedomain.Hydrodynamics]:
        """The linear seakeeping model in use (hydrodynamics.model linear), else None."""
        return self._hydro

    def reset(self) -> None:
        """Initial state from the configuration, controller integrators zero, ocean time 0."""
        self._targets = Targets()
        if self.vessel is not None:
            self.vessel.reset()
        self._configure()
        radiation_states = 0 if self._hydro is None else self._hydro.state_count
        self._state = np.zeros(layout.STATE_SIZE + radiation_states)
        self._frame = 0
        position, orientation = self._initial_pose()
        self._set_pose(position, orientation, self.config['ship.initial_velocity'],
                       self.config['ship.initial_angular_velocity'])
        self._grid_time = 0.0
        self._grid = self._grids(0)
        self.state = self._evaluate_forces()

    def step(self, frames: int = 1) -> ShipState:
        """Advance ``frames`` frames (each ONE compiled call) and return the new state.

        Raises :class:`~ship_sim.errors.InstabilityError` (the cause:
        :mod:`ship_sim.dynamics.guard`)
        when a frame ends non-finite or absurd; the simulation is then back at the last good
        frame.
        """
        out = np.zeros(layout.OUT_SIZE)
        for _ in range(int(frames)):
            good = self.snapshot()
            t0 = self._frame / self.frame_rate
            t1 = (self._frame + 1) / self.frame_rate
            end = self._grids(self._frame + 1)
            p = self._params
            p[layout.P_GRID_T0] = t0
            p[layout.P_GRID_T1] = t1
            p[layout.P_ZMAX] = self._outside_bound()
            self._state[layout.S_TIME] = t0
            start, stop = self._kernel_grids(self._grid), self._kernel_grids(end)
            if self.vessel is not None:       # autopilot, allocation, actuators (held)
                self.vessel.update(self, 1.0 / self.frame_rate, p)
            if self._hydro is not None:
                self._hydro.set_excitation(p, self._state, self._axes, self._bow, t0, t1)
            if self._pressure is None:
                kernel.advance_frame(self._state, self._tri, self._verts, self._tables, p,
                                     self._modes, self._drift_coef, self._kick_coef,
                                     self._key_times, self._key_pos, start[0], start[1],
                                     stop[0], stop[1], out)
            else:                            # the incident pressure's levels at both ends
                kernel.advance_frame_levels(
                    self._state, self._tri, self._verts, self._tables, p, self._modes,
                    self._drift_coef,
                    self._kick_coef, self._key_times, self._key_pos, start[0], start[1],
                    stop[0], stop[1], self._pressure.levels(self._frame),
                    self._pressure.levels(self._frame + 1), self._pressure.level_z, out)
            self._frame += 1
            self._state[layout.S_TIME] = t1
            self._grid = end
            self._grid_time = t1
            self.state = self._make_state(out[OUT.span('force')],
                                          out[OUT.span('torque')],
                                          out[layout.O_WET_AREA])
            cause = guard.check(self.state, self._limits)
            if cause is not None:
                self.restore(good)
                raise InstabilityError(cause)
        return self.state

    def apply_config(self, config: Config) -> None:
        """Apply live parameter changes; ParameterError naming a changed read_only parameter."""
        changed = sorted(self.config.changed(config))
        frozen = [name for name in changed if PARAMETERS_BY_NAME[name].read_only]
        if frozen:
            raise ParameterError(f"parameter '{frozen[0]}' is read-only while running (it needs "
                                 'a rebuild of the ocean or the hull); restart to change it.')
        self.config = config
        if {'density', 'gravity', 'hydrostatics.method'} & set(changed):
            self._equilibrium_pose = None        # ship.start_at_equilibrium: re-solve on reset
        self._configure()

    def set_target(self, position=None, velocity=None, yaw=None) -> None:
        """Override the configured PID targets (position m, velocity m/s, yaw rad) until reset."""
        changes = {}
        if position is not None:
            changes['position'] = tuple(_vector(position, 'target position'))
        if velocity is not None:
            changes['velocity'] = tuple(_vector(velocity, 'target velocity'))
        if yaw is not None:
            yaw_value = _vector(yaw, 'target yaw', 1)[0]
            changes['yaw'] = float(math.remainder(yaw_value, 2.0 * math.pi))
        self._targets = replace(self._targets, **changes)
        if self.vessel is not None:
            self.vessel.resume()
        self._configure()

    @property
    def targets(self) -> Targets:
        """The :meth:`set_target` overrides in force (fields None: the configured ones)."""
        return self._targets

    def clear_targets(self) -> None:
        """Drop the :meth:`set_target` overrides: back to the configured (parameter) targets,
        fixed or keyframed, keeping the motion (pose, velocities, controller integrals, frame).

        The same as ``snapshot(); reset(); restore(snapshot)``, without the reset's work.
        """
        self._targets = Targets()
        self._configure()

    def find_equilibrium(self):
        """Place the ship at calm-water rest (x, y, yaw kept), at rest; return the report."""
        # scipy's yaw, as the equilibrium pose always had it
        yaw = float(Rotation.from_quat(self.state.orientation).as_euler('xyz')[2])
        report = solve_equilibrium(self.config, self.hull, position=self.state.position,
                                   yaw=yaw)
        self._set_pose(report.position, report.orientation, np.zeros(3), np.zeros(3))
        self._state[STATE.span('integral')] = 0.0
        self._state[layout.S_HEADING] = 0.0
        self._state[layout.STATE_SIZE:] = 0.0           # radiation states: at rest
        self.state = self._evaluate_forces()
        return report

    def snapshot(self) -> object:
        """An opaque copy of the dynamic state (pose, velocities, integrals, frame, ocean)."""
        return _Snapshot(self._state.copy(), self._frame, self._grid, self.state,
                         None if self.vessel is None else self.vessel.snapshot())

    def restore(self, snapshot: object) -> None:
        """Return to a :meth:`snapshot` (configuration and targets stay as they are now)."""
        if not isinstance(snapshot, _Snapshot):
            raise ParameterError('restore expects a snapshot made by Simulation.snapshot().')
        self._state = snapshot.state.copy()
        self._frame = snapshot.frame
        self._grid = snapshot.grids
        self._grid_time = snapshot.frame / self.frame_rate
        self.state = snapshot.ship_state
        if self.vessel is not None and snapshot.vessel is not None:
            self.vessel.restore(snapshot.vessel)

    def render_vertices(self) -> np.ndarray:
        """Render mesh vertices in the world: p_cm + R (v_model - c_model), thesis (2.6)."""
        rot = rotation.rotation_matrix(self.state.orientation)
        local = np.asarray(self.hull.render_vertices, float) - self.hull.center_of_mass
        return self.state.position + local @ rot.T

    def wave_height_grid(self, t: Optional[float] = None) -> np.ndarray:
        """(N, N) world surface heights incl. sea level at time t (default: now), m.

        The exact grid: with ``ocean.precision`` float32 it is computed afresh (the solver's
        recurrence grid differs from it by ~1e-7 m).
        """
        n = self.ocean.grid_size
        t = self._grid_time if t is None else float(t)
        if t == self._grid_time and self.config['ocean.precision'] == 'float64':
            if self.ocean.is_flat:
                return np.full((n, n), self.ocean.sea_level)
            return self._grid[0] + self.ocean.sea_level
        return self.ocean.height_grid(t) + self.ocean.sea_level

    def kernel_inputs(self) -> dict:
        """The kernel's current argument arrays (for benchmarks and tests; do not modify);
        ``tables`` is the pair of float32 tables (:func:`kernel.forces.precision_tables`)."""
        return {'tri': self._tri, 'verts': self._verts, 'tables': self._tables,
                'params': self._params,
                'modes': self._modes, 'drift_coef': self._drift_coef,
                'kick_coef': self._kick_coef, 'state': self._state}
