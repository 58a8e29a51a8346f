"""The packed arrays the compiled kernel reads and writes: one declaration per layout.

Each layout is a list of named fields with their sizes; the offsets are generated from it
(fields in declaration order, no gaps, no overlap) and bound to plain module-level integers
(``S_POS``, ``P_MASS``, ...), which numba freezes into the compiled code as constants.  The
Simulation (:mod:`ship_sim.dynamics.simulation`) packs the arrays with these names and the
kernel (:mod:`ship_sim.dynamics.kernel`) unpacks them with the same names; nothing else
numbers a slot.

- ``STATE`` (``S_``): the rigid body, the controller integrals and the time, float64;
- ``TRIANGLE`` (``T_``): one row of the triangle table (principal body frame), float64;
- ``VERTEX`` (``V_``): one row of the vertex table, the triangle's corners, float64;
- ``PARAMS`` (``P_``): physical constants, solver step, controller, hull box, float64;
- ``MODES`` (``M_``): integer switches, int64;
- ``OUT`` (``O_``): what a frame reports, float64;
- ``WINDOW`` (``W_``): the ocean window of a frame (kernel-internal), float64;
- ``LOAD`` (``L_``): the body-frame pressure load of one evaluation (kernel-internal);
- ``CONTROL`` (``C_``): the controller's force and yaw torque (kernel-internal);
- ``SINGLE`` (``F_``): the float32 rows of the triangle table (``solver.precision`` float32);
- ``BAND`` (``B_``): float64 rows of the triangle and vertex tables for the branch-free
  clipping of the 'level' waterline's band in that mode in still water (on waves the same
  pass reads ``SINGLE``).

Each layout's size has a constant too: ``STATE_SIZE``, ``TRI_COLS``, ``VERTEX_COLS``,
``PARAM_SIZE``, ``MODE_SIZE``, ``OUT_SIZE``, ``WIN_INFO_SIZE``, ``LOAD_SIZE``,
``CONTROL_SIZE``, ``SINGLE_ROWS``, ``BAND_ROWS`` (:data:`LAYOUTS`).
"""
from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class Field:
    """One named slot range of a packed vector: ``size`` consecutive entries."""

    name: str
    size: int
    doc: str


class Layout:
    """Fields laid out one after another in declaration order; offsets and size derived.

    ``prefix`` is the prefix of the module constants bound to the offsets (``S_`` for
    ``STATE``): field ``pos`` of ``STATE`` is the constant ``S_POS``.
    """

    def __init__(self, name: str, prefix: str, fields: tuple[Field, ...]) -> None:
        self.name = name
        self.prefix = prefix
        self.fields = tuple(fields)
        offsets = {}
        offset = 0
        for field in self.fields:
            if field.name in offsets:
                raise ValueError(f'layout {name}: field {field.name!r} declared twice')
            if field.size < 1:
                raise ValueError(f'layout {name}: field {field.name!r} needs a positive size')
            offsets[field.name] = offset
            offset += field.size
        self._offsets = offsets
        self.size = offset

    def offset(self, name: str) -> int:
        """First index of field ``name``."""
        return self._offsets[name]

    def span(self, name: str) -> slice:
        """The slice of field ``name`` (for numpy packing: ``state[STATE.span('pos')]``)."""
        start = self._offsets[name]
        return slice(start, start + self.field(name).size)

    def field(self, name: str) -> Field:
        for field in self.fields:
            if field.name == name:
                return field
        raise KeyError(name)

    def constants(self) -> dict[str, int]:
        """Constant name -> offset for every field, e.g. ``{'S_POS': 0, 'S_QUAT': 3, ...}``."""
        return {self.prefix + name.upper(): offset for name, offset in self._offsets.items()}


# --- integer codes (no string dispatch in the hot loop) -------------------------------------
ROTATION_THESIS = 0
ROTATION_MOMENTUM = 1
ROTATION_MODES = {'thesis': ROTATION_THESIS, 'momentum': ROTATION_MOMENTUM}
HYDRO_CENTROID = 0
HYDRO_CLIPPED = 1
HYDRO_METHODS = {'centroid': HYDRO_CENTROID, 'clipped': HYDRO_CLIPPED}
HYDRO_LEVEL = 2        # 'clipped' with hydrostatics.waterline 'level'
# hydrodynamics.model (ship_sim/dynamics/kernel/radiation.py): the thesis' pressure alone, or
# Cummins' linear radiation + excitation + added mass on the still-water hydrostatics
HYDRODYNAMICS_THESIS = 0
HYDRODYNAMICS_LINEAR = 1
HYDRODYNAMICS_MODELS = {'thesis': HYDRODYNAMICS_THESIS, 'linear': HYDRODYNAMICS_LINEAR}
# solver.precision (ship_sim/dynamics/kernel/forces.py): the float64 triangle sums, or the
# float32 two-phase ones (the rigid state stays float64 either way)
PRECISION_FLOAT64 = 0
PRECISION_FLOAT32 = 1
PRECISIONS = {'float64': PRECISION_FLOAT64, 'float32': PRECISION_FLOAT32}
# hydrodynamics.froude_krylov (ship_sim/dynamics/kernel/froude_krylov.py): the linear FK force
# inside X, or the incident pressure integrated on the instantaneous wetted surface
FROUDE_KRYLOV_LINEAR = 0
FROUDE_KRYLOV_NONLINEAR = 1
FROUDE_KRYLOV_MODELS = {'linear': FROUDE_KRYLOV_LINEAR, 'nonlinear': FROUDE_KRYLOV_NONLINEAR}

# --- state vector ---------------------------------------------------------------------------
STATE = Layout('state', 'S_', (
    Field('pos', 3, 'COM, world, m'),
    Field('quat', 4, 'principal-frame -> world unit quaternion x, y, z, w'),
    Field('vel', 3, 'COM velocity, world, m/s'),
    Field('omega', 3, 'angular velocity, world, rad/s'),
    Field('momentum', 3, 'angular momentum about the COM, world, kg m^2/s'),
    Field('integral', 3, 'PID error integral, m s'),
    Field('heading', 1, 'heading error integral, rad s'),
    Field('time', 1, 'simulation (ocean) time, s'),
))
S_POS = STATE.offset('pos')
S_QUAT = STATE.offset('quat')
S_VEL = STATE.offset('vel')
S_OMEGA = STATE.offset('omega')
S_MOMENTUM = STATE.offset('momentum')
S_INTEGRAL = STATE.offset('integral')
S_HEADING = STATE.offset('heading')
S_TIME = STATE.offset('time')
STATE_SIZE = STATE.size

# --- triangle table columns (principal body frame, relative to the COM) ---------------------
TRIANGLE = Layout('triangle', 'T_', (
    Field('r', 3, 'centroid offset r_a,init, m'),
    Field('an', 3, 'A n, m^2'),
    Field('am', 3, 'A (r x n), m^3'),
    Field('area', 1, 'A, m^2'),
    Field('radius', 1, 'max distance of a vertex from the centroid, m'),
    Field('n', 3, 'unit normal'),
    Field('key_centroid', 1, 'centroid height along the model z axis above the COM (rows '
                             'sorted by it)'),
    Field('key_lowest', 1, 'min over this and all later rows of (that height - radius)'),
))
T_R = TRIANGLE.offset('r')
T_AN = TRIANGLE.offset('an')
T_AM = TRIANGLE.offset('am')
T_AREA = TRIANGLE.offset('area')
T_RADIUS = TRIANGLE.offset('radius')
T_N = TRIANGLE.offset('n')
T_KEY_CENTROID = TRIANGLE.offset('key_centroid')
T_KEY_LOWEST = TRIANGLE.offset('key_lowest')
TRI_COLS = TRIANGLE.size

# --- vertex table columns: the triangle's corners (principal frame, relative to the COM) ----
VERTEX = Layout('vertex', 'V_', (
    Field('corner0', 3, 'first corner, m'),
    Field('corner1', 3, 'second corner, m'),
    Field('corner2', 3, 'third corner, m'),
    Field('level_moment', 9, '[n]x M, M = A/12 sum (corner - centroid)(...)^T, row-major, '
                             'm^4 (torque term of the level waterline)'),
    Field('level_moment_sum', 9, 'level_moment summed over this and all earlier rows, m^4'),
    Field('radius_prefix', 1, 'max radius over this and all earlier rows, m'),
    # the still-water closed forms of the fully wet rows [0, a] (depth d = base - up . r is
    # linear in r): sum d A n = base S_an - P_an up, sum d A (r x n) = base S_am - P_am up
    Field('an_sum', 3, 'S_an: A n summed over this and all earlier rows, m^2'),
    Field('an_r_sum', 9, 'P_an: (A n) r^T summed likewise, row-major, m^3'),
    Field('am_sum', 3, 'S_am: A (r x n) summed likewise, m^3'),
    Field('am_r_sum', 9, 'P_am: A (r x n) r^T summed likewise, row-major, m^4'),
    Field('area_sum', 1, 'A summed likewise, m^2'),
))
V_CORNER0 = VERTEX.offset('corner0')
V_CORNER1 = VERTEX.offset('corner1')
V_CORNER2 = VERTEX.offset('corner2')
V_LEVEL_MOMENT = VERTEX.offset('level_moment')
V_LEVEL_MOMENT_SUM = VERTEX.offset('level_moment_sum')
V_RADIUS_PREFIX = VERTEX.offset('radius_prefix')
V_AN_SUM = VERTEX.offset('an_sum')
V_AN_R_SUM = VERTEX.offset('an_r_sum')
V_AM_SUM = VERTEX.offset('am_sum')
V_AM_R_SUM = VERTEX.offset('am_r_sum')
V_AREA_SUM = VERTEX.offset('area_sum')
VERTEX_COLS = VERTEX.size

# --- solver.precision float32: the triangle table as float32 rows (structure of arrays) ----
# single[F_R + k, a] is column k of triangle a's centroid offset; the rows copy TRIANGLE and
# VERTEX fields (ship_sim/dynamics/kernel/forces.py)
SINGLE = Layout('single', 'F_', (
    Field('r', 3, 'centroid offset r_a,init, m'),
    Field('an', 3, 'A n, m^2'),
    Field('am', 3, 'A (r x n), m^3'),
    Field('area', 1, 'A, m^2'),
    Field('edge', 9, 'corner k - centroid, k = 0, 1, 2, m (the level waterline on waves)'),
    Field('n', 3, 'unit normal'),
))
F_R = SINGLE.offset('r')
F_AN = SINGLE.offset('an')
F_AM = SINGLE.offset('am')
F_AREA = SINGLE.offset('area')
F_EDGE = SINGLE.offset('edge')
F_N = SINGLE.offset('n')
SINGLE_ROWS = SINGLE.size

# --- float32 sums, 'level' waterline in still water: the rows it may cross, float64 ---------
# band[B_EDGE + 3 k + c, a] is component c of corner k minus the centroid of triangle a: the
# branch-free float64 clipping pass over contiguous rows (ship_sim/dynamics/kernel/forces.py)
BAND = Layout('band', 'B_', (
    Field('r', 3, 'centroid offset r_a,init, m'),
    Field('edge', 9, 'corner k - centroid, k = 0, 1, 2, m'),
    Field('n', 3, 'unit normal'),
    Field('an', 3, 'A n, m^2'),
    Field('am', 3, 'A (r x n), m^3'),
    Field('area', 1, 'A, m^2'),
))
B_R = BAND.offset('r')
B_EDGE = BAND.offset('edge')
B_N = BAND.offset('n')
B_AN = BAND.offset('an')
B_AM = BAND.offset('am')
B_AREA = BAND.offset('area')
BAND_ROWS = BAND.size

# --- parameter vector -----------------------------------------------------------------------
PARAMS = Layout('params', 'P_', (
    Field('density', 1, 'kg/m^3'),
    Field('gravity', 1, 'm/s^2'),
    Field('sea_level', 1, 'm'),
    Field('step', 1, 'solver step h, s'),
    Field('grid_t0', 1, 'time of eta0/rate0, s'),
    Field('grid_t1', 1, 'time of eta1/rate1, s'),
    Field('cell', 1, 'ocean cell size L/N, m'),
    Field('zmax', 1, 'world height above which no triangle outside the window can be wet, m'),
    Field('mass', 1, 'kg'),
    Field('inv_inertia', 3, 'principal moments^-1, 1/(kg m^2)'),
    Field('inertia', 3, 'principal moments, kg m^2'),
    Field('first_moment', 3, 'sum m_a r_a (principal frame), kg m (~0: gravity torque)'),
    Field('bow', 3, 'model x axis in the principal frame'),
    Field('kp', 3, 'N/m'),
    Field('ki', 3, 'N/(m s)'),
    Field('kd', 3, 'N s/m'),
    Field('target_pos', 3, 'm'),
    Field('target_vel', 3, 'm/s'),
    Field('integral_limit', 1, 'm s (0 = none)'),
    Field('heading_kp', 1, 'N m/rad'),
    Field('heading_ki', 1, 'N m/(rad s)'),
    Field('heading_kd', 1, 'N m s/rad'),
    Field('heading_target', 1, 'rad'),
    Field('angular_damping', 1, 'fraction per solver step'),
    Field('linear_damping', 1, '1/s'),
    Field('box_center', 3, "centre of the hull's bounding box, principal frame, m"),
    Field('box_half', 3, 'its half extents, m'),
    Field('up', 3, 'the model z axis in the principal frame'),
    Field('reach', 1, 'max distance of a hull point from the model z axis through the COM, m'),
    # vessel (control.mode actuators; ship_sim/dynamics/kernel/vessel.py), model frame
    Field('model_axes', 9, 'A with model = A principal, row-major'),
    Field('thrust_force', 3, "the actuators' force for the frame, model frame, N"),
    Field('thrust_torque', 3, 'their torque about the COM, model frame, N m'),
    Field('surge_coef', 1, '1/2 rho S (1 + k), kg/m'),
    Field('surge_length_nu', 1, 'waterline length / kinematic viscosity, s/m'),
    Field('surge_z', 1, 'model z of the surge resistance relative to the COM, m'),
    Field('curve_count', 1, 'points of the user resistance curve (0 = ITTC-57)'),
    Field('curve_speed', 16, 'its speeds, m/s (first 0)'),
    Field('curve_force', 16, 'its resistances, N (first 0)'),
    Field('strip_x', 40, 'cross-flow strip centres, model x relative to the COM, m'),
    Field('strip_coef', 40, '1/2 rho C_D T dx per strip, kg/m'),
    Field('strip_z', 40, 'model z of each strip force relative to the COM, m'),
    Field('current', 3, 'current velocity, world, m/s'),
    Field('wind', 3, 'true wind velocity, world, m/s (z unused)'),
    Field('wind_coef', 2, '1/2 rho_air c_x A_F and 1/2 rho_air c_y A_L, kg/m'),
    Field('wind_arm', 2, 'model x and z of the lateral windage centroid relative to the COM, m'),
    Field('hull_linear_on', 1, '1 = linear hull derivatives on (vessel.linear_derivatives)'),
    Field('hull_linear', 4, '1/2 rho (L^2 Y_v, L^3 Y_r, L^3 N_v, L^4 N_r) primed, midship'),
    Field('hull_arm', 1, 'model x of midship relative to the COM, m'),
    Field('roll_damping', 2, 'viscous roll damping b1 (N m s/rad), b2 (N m s^2/rad^2) about the '
          'model x axis (hydrodynamics.model thesis; the linear model has its own)'),
    # hydrodynamics.froude_krylov nonlinear (ship_sim/dynamics/kernel/froude_krylov.py)
    Field('wave_depth', 1, 'water depth h of the stretched incident pressure, m (0 = deep)'),
))
P_DENSITY = PARAMS.offset('density')
P_GRAVITY = PARAMS.offset('gravity')
P_SEA_LEVEL = PARAMS.offset('sea_level')
P_STEP = PARAMS.offset('step')
P_GRID_T0 = PARAMS.offset('grid_t0')
P_GRID_T1 = PARAMS.offset('grid_t1')
P_CELL = PARAMS.offset('cell')
P_ZMAX = PARAMS.offset('zmax')
P_MASS = PARAMS.offset('mass')
P_INV_INERTIA = PARAMS.offset('inv_inertia')
P_INERTIA = PARAMS.offset('inertia')
P_FIRST_MOMENT = PARAMS.offset('first_moment')
P_BOW = PARAMS.offset('bow')
P_KP = PARAMS.offset('kp')
P_KI = PARAMS.offset('ki')
P_KD = PARAMS.offset('kd')
P_TARGET_POS = PARAMS.offset('target_pos')
P_TARGET_VEL = PARAMS.offset('target_vel')
P_INTEGRAL_LIMIT = PARAMS.offset('integral_limit')
P_HEADING_KP = PARAMS.offset('heading_kp')
P_HEADING_KI = PARAMS.offset('heading_ki')
P_HEADING_KD = PARAMS.offset('heading_kd')
P_HEADING_TARGET = PARAMS.offset('heading_target')
P_ANGULAR_DAMPING = PARAMS.offset('angular_damping')
P_LINEAR_DAMPING = PARAMS.offset('linear_damping')
P_BOX_CENTER = PARAMS.offset('box_center')
P_BOX_HALF = PARAMS.offset('box_half')
P_UP = PARAMS.offset('up')
P_REACH = PARAMS.offset('reach')
P_MODEL_AXES = PARAMS.offset('model_axes')
P_THRUST_FORCE = PARAMS.offset('thrust_force')
P_THRUST_TORQUE = PARAMS.offset('thrust_torque')
P_SURGE_COEF = PARAMS.offset('surge_coef')
P_SURGE_LENGTH_NU = PARAMS.offset('surge_length_nu')
P_SURGE_Z = PARAMS.offset('surge_z')
P_CURVE_COUNT = PARAMS.offset('curve_count')
P_CURVE_SPEED = PARAMS.offset('curve_speed')
P_CURVE_FORCE = PARAMS.offset('curve_force')
P_STRIP_X = PARAMS.offset('strip_x')
P_STRIP_COEF = PARAMS.offset('strip_coef')
P_STRIP_Z = PARAMS.offset('strip_z')
P_CURRENT = PARAMS.offset('current')
P_WIND = PARAMS.offset('wind')
P_WIND_COEF = PARAMS.offset('wind_coef')
P_WIND_ARM = PARAMS.offset('wind_arm')
P_HULL_LINEAR_ON = PARAMS.offset('hull_linear_on')
P_HULL_LINEAR = PARAMS.offset('hull_linear')
P_HULL_ARM = PARAMS.offset('hull_arm')
P_ROLL_DAMPING = PARAMS.offset('roll_damping')
P_WAVE_DEPTH = PARAMS.offset('wave_depth')
VESSEL_STRIPS = PARAMS.field('strip_x').size
VESSEL_CURVE_POINTS = PARAMS.field('curve_speed').size
PARAM_SIZE = PARAMS.size

# --- integer mode vector --------------------------------------------------------------------
MODES = Layout('modes', 'M_', (
    Field('substeps', 1, 'solver steps per frame'),
    Field('rotation', 1, 'ROTATION_THESIS or ROTATION_MOMENTUM'),
    Field('hydro', 1, 'HYDRO_CENTROID or HYDRO_CLIPPED'),
    Field('flat', 1, '1: calm water, the ocean is not sampled'),
    Field('trajectory', 1, '1: keyframe target'),
    Field('fixed_velocity', 1, '1: target velocity fixed even with a trajectory'),
    Field('hydrodynamics', 1, 'HYDRODYNAMICS_THESIS or HYDRODYNAMICS_LINEAR'),
    Field('vessel', 1, '1: thrust, resistance and wind in the kick (control.mode actuators)'),
    Field('precision', 1, 'PRECISION_FLOAT64 or PRECISION_FLOAT32 (the triangle sums)'),
    Field('froude_krylov', 1, 'FROUDE_KRYLOV_LINEAR or FROUDE_KRYLOV_NONLINEAR'),
))
M_SUBSTEPS = MODES.offset('substeps')
M_ROTATION = MODES.offset('rotation')
M_HYDRO = MODES.offset('hydro')
M_FLAT = MODES.offset('flat')
M_TRAJECTORY = MODES.offset('trajectory')
M_FIXED_VELOCITY = MODES.offset('fixed_velocity')
M_HYDRODYNAMICS = MODES.offset('hydrodynamics')
M_VESSEL = MODES.offset('vessel')
M_PRECISION = MODES.offset('precision')
M_FROUDE_KRYLOV = MODES.offset('froude_krylov')
MODE_SIZE = MODES.size

# --- output vector --------------------------------------------------------------------------
OUT = Layout('out', 'O_', (
    Field('force', 3, "hydrostatic pressure force at the frame's end, world, N"),
    Field('torque', 3, 'its torque about the COM, world, N m'),
    Field('wet_area', 1, 'wetted area, m^2'),
    Field('evaluations', 1, "triangle evaluations done (the frame's force passes x "
                            'triangles)'),
))
O_FORCE = OUT.offset('force')
O_TORQUE = OUT.offset('torque')
O_WET_AREA = OUT.offset('wet_area')
O_EVALUATIONS = OUT.offset('evaluations')
OUT_SIZE = OUT.size

# --- the ocean window: the grid nodes under the hull, time-interpolated once per evaluation --
WINDOW = Layout('window', 'W_', (
    Field('j0', 1, 'first window column (unwrapped grid index)'),
    Field('i0', 1, 'first window row'),
    Field('nx', 1, 'window columns'),
    Field('ny', 1, 'window rows'),
    Field('use', 1, '1: the window holds the time-interpolated heights of the current '
                    'evaluation'),
    Field('zmax_frame', 1, 'bound on the surface (incl. sea level) inside the window for the '
                           'frame'),
    Field('zmax', 1, 'bound for the current evaluation inside the window'),
    Field('zmin', 1, 'lower bound on the surface inside the window for the current evaluation'),
))
W_J0 = WINDOW.offset('j0')
W_I0 = WINDOW.offset('i0')
W_NX = WINDOW.offset('nx')
W_NY = WINDOW.offset('ny')
W_USE = WINDOW.offset('use')
W_ZMAX_FRAME = WINDOW.offset('zmax_frame')
W_ZMIN = WINDOW.offset('zmin')
W_ZMAX = WINDOW.offset('zmax')
WIN_INFO_SIZE = WINDOW.size

# --- the pressure load of one evaluation, principal body frame ------------------------------
LOAD = Layout('load', 'L_', (
    Field('force', 3, 'pressure force, body frame, N'),
    Field('torque', 3, 'its torque about the COM, body frame, N m'),
    Field('wet_area', 1, 'wetted area, m^2'),
))
L_FORCE = LOAD.offset('force')
L_TORQUE = LOAD.offset('torque')
L_WET_AREA = LOAD.offset('wet_area')
LOAD_SIZE = LOAD.size

# --- the controller's output at the current pose --------------------------------------------
CONTROL = Layout('control', 'C_', (
    Field('force', 3, 'PID position + integral force, world, N'),
    Field('torque_z', 1, 'heading torque about world z, N m'),
))
C_FORCE = CONTROL.offset('force')
C_TORQUE_Z = CONTROL.offset('torque_z')
CONTROL_SIZE = CONTROL.size

# --- hydrodynamics.model linear: the block after PARAMS (params[PARAM_SIZE:]) ---------------
# The radiation states z follow the state vector (state[STATE_SIZE:], n_states of them), so
# snapshots carry them.  After this fixed header comes the sparse radiation model (real modal
# form, model axes; ship_sim/seakeeping/timedomain.py, pack): [n_phi, n_gamma, n_c], the
# (row, column) lists of Phi's terms, the (row, input mode) lists of Gamma's, the (output mode,
# state, value) lists of C_r's, then per solver stage k the values of Phi_k and Gamma_k, the
# exact flow of z over half its kick (ship_sim/dynamics/kernel/radiation.py).
HYDRO = Layout('hydro', 'H_', (
    Field('n_states', 1, 'radiation states n'),
    Field('exc_t0', 1, 'time of the excitation at the frame start, s'),
    Field('exc_t1', 1, 'time of the excitation at the frame end, s'),
    Field('exc0', 6, 'wave excitation force and moment at exc_t0, principal frame'),
    Field('exc_rate0', 6, 'its time derivative at exc_t0'),
    Field('exc1', 6, 'wave excitation at exc_t1, principal frame'),
    Field('exc_rate1', 6, 'its time derivative at exc_t1'),
    Field('inv_mass', 36, '(M + A_inf)^-1 about the COM, principal frame, row-major'),
    Field('axes', 9, 'principal -> model axes (model = axes @ principal), row-major'),
    Field('roll_axis', 3, 'the model x (roll) axis in the principal frame'),
    Field('roll_linear', 1, 'viscous roll damping, linear part, N m s/rad'),
    Field('roll_quadratic', 1, 'viscous roll damping, quadratic part, N m s^2/rad^2'),
))
H_N_STATES = HYDRO.offset('n_states')
H_EXC_T0 = HYDRO.offset('exc_t0')
H_EXC_T1 = HYDRO.offset('exc_t1')
H_EXC0 = HYDRO.offset('exc0')
H_EXC_RATE0 = HYDRO.offset('exc_rate0')
H_EXC1 = HYDRO.offset('exc1')
H_EXC_RATE1 = HYDRO.offset('exc_rate1')
H_INV_MASS = HYDRO.offset('inv_mass')
H_AXES = HYDRO.offset('axes')
H_ROLL_AXIS = HYDRO.offset('roll_axis')
H_ROLL_LINEAR = HYDRO.offset('roll_linear')
H_ROLL_QUADRATIC = HYDRO.offset('roll_quadratic')
HYDRO_SIZE = HYDRO.size

#: Every layout, with the name of its size constant.
LAYOUTS = {'STATE_SIZE': STATE, 'TRI_COLS': TRIANGLE, 'VERTEX_COLS': VERTEX,
           'PARAM_SIZE': PARAMS, 'MODE_SIZE': MODES, 'OUT_SIZE': OUT, 'WIN_INFO_SIZE': WINDOW,
           'LOAD_SIZE': LOAD, 'CONTROL_SIZE': CONTROL, 'HYDRO_SIZE': HYDRO,
           'SINGLE_ROWS': SINGLE, 'BAND_ROWS': BAND}

__all__ = (['Field', 'Layout', 'LAYOUTS', 'HYDRO_CENTROID', 'HYDRO_CLIPPED', 'HYDRO_METHODS',
            'HYDRODYNAMICS_THESIS', 'HYDRODYNAMICS_LINEAR', 'HYDRODYNAMICS_MODELS', 'HYDRO',
            'PRECISION_FLOAT32', 'PRECISION_FLOAT64', 'PRECISIONS', 'SINGLE', 'BAND',
            'FROUDE_KRYLOV_LINEAR', 'FROUDE_KRYLOV_NONLINEAR', 'FROUDE_KRYLOV_MODELS',
            'ROTATION_MOMENTUM', 'ROTATION_MODES', 'ROTATION_THESIS', 'STATE', 'TRIANGLE',
            'VERTEX', 'PARAMS', 'MODES', 'OUT', 'WINDOW', 'LOAD', 'CONTROL', 'VESSEL_STRIPS',
            'VESSEL_CURVE_POINTS']
           + list(LAYOUTS)
           + [name for layout in LAYOUTS.values() for name in layout.constants()])
