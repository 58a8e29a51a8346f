"""The parameter table: the one source of truth for names, types, defaults, units and ranges.

The library, the ``ship-sim`` command line, the YAML files in ``config/`` and the ROS 2 node all
read :data:`PARAMETERS`.  Names are dotted (``ocean.wind_speed``), exactly as they appear as
ROS 2 parameters; a ROS 2 parameters file nests them (``ocean: {wind_speed: 10.0}``).
"""
from __future__ import annotations

import math
from typing import Any

from ship_sim.config.spec import BOOL, DOUBLE, DOUBLE_ARRAY, INTEGER, ParameterSpec, STRING


def _p(name, kind, default, description, unit='', **kw) -> ParameterSpec:
    return ParameterSpec(name, kind, default, description, unit, **kw)


SPECTRA = ('flat', 'phillips', 'pierson_moskowitz', 'jonswap', 'tma', 'ochi', 'regular')
SPREADINGS = ('none', 'cos2s', 'mitsuyasu', 'donelan_banner', 'cos2')
SOLVER_METHODS = ('leapfrog', 'composition4', 'sixth', 'composition6')
HYDROSTATICS_METHODS = ('centroid', 'clipped')
OCEAN_PRECISIONS = ('float32', 'float64')
SOLVER_PRECISIONS = ('float64', 'float32')
HYDROSTATICS_WATERLINES = ('level', 'corners')
ROTATION_METHODS = ('momentum', 'thesis')
INSTABILITY_ACTIONS = ('hold', 'reset', 'pause')
CONTROL_MODES = ('auto', 'force', 'actuators')

# The table.  Group by thesis section; keep descriptions one line, units SI.
PARAMETERS: tuple[ParameterSpec, ...] = (
    # --- environment ---------------------------------------------------------------------------
    _p('gravity', DOUBLE, 9.8, 'Gravitational acceleration (the thesis uses 9.8).', 'm/s^2',
       minimum=0.0, maximum=100.0, exclusive_minimum=True),
    _p('density', DOUBLE, 1020.0, 'Fluid density rho in the hydrostatic force (thesis 2.19).',
       'kg/m^3', minimum=0.0, maximum=30000.0, exclusive_minimum=True),

    # --- ocean (thesis 2.2, Tessendorf) --------------------------------------------------------
    _p('ocean.spectrum', STRING, 'ochi', 'Wave spectrum of the FFT ocean.',
       choices=SPECTRA, read_only=True),
    _p('ocean.significant_wave_height', DOUBLE, 0.54,
       'Rescale the spectrum so 4*sqrt(m0) equals this; 0 = from the physical law.', 'm',
       minimum=0.0, maximum=30.0, read_only=True),
    _p('ocean.peak_period', DOUBLE, 0.0,
       'Peak period for PM/JONSWAP/TMA; 0 = from wind speed and fetch.', 's',
       minimum=0.0, maximum=60.0, read_only=True),
    _p('ocean.wind_speed', DOUBLE, 10.0, 'Wind speed (10 m above the sea).', 'm/s',
       minimum=0.0, maximum=80.0, read_only=True),
    _p('ocean.wind_direction', DOUBLE, 0.0,
       'Direction the wind (and the waves) travel to, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi, read_only=True),
    _p('ocean.fetch', DOUBLE, 100000.0, 'Fetch for JONSWAP/TMA.', 'm',
       minimum=0.0, maximum=1.0e7, exclusive_minimum=True, read_only=True),
    _p('ocean.depth', DOUBLE, 0.0, 'Water depth; 0 = deep water.', 'm',
       minimum=0.0, maximum=20000.0, read_only=True),
    _p('ocean.spreading', STRING, 'mitsuyasu', 'Directional spreading function.',
       choices=SPREADINGS, read_only=True),
    _p('ocean.spreading_exponent', DOUBLE, 10.0, "Exponent s of the 'cos2s' spreading.", '',
       minimum=0.0, maximum=1000.0, read_only=True),
    _p('ocean.jonswap_gamma', DOUBLE, 3.3, 'JONSWAP/TMA peak enhancement factor gamma.', '',
       minimum=1.0, maximum=20.0, read_only=True),
    _p('ocean.phillips_alpha', DOUBLE, 8.1e-3,
       'Phillips constant alpha (thesis 2.15 amplitude A = alpha*pi/L^2).', '',
       minimum=0.0, maximum=1.0, read_only=True),
    _p('ocean.ochi_parameters', DOUBLE_ARRAY, (),
       'Ochi-Hubble [Hs1, Hs2, wm1, wm2, lambda1, lambda2] (m, m, rad/s, rad/s, -, -); '
       'empty = the most-probable family from significant_wave_height.', '',
       minimum=0.0, read_only=True),
    _p('ocean.grid_size', INTEGER, 256, 'FFT grid cells per side N (a power of two).', '',
       minimum=4, maximum=4096, read_only=True),
    _p('ocean.patch_size', DOUBLE, 400.0, 'Side L of the periodic ocean patch.', 'm',
       minimum=0.0, maximum=1.0e6, exclusive_minimum=True, read_only=True),
    _p('ocean.seed', INTEGER, 1, 'Random seed: with the other ocean parameters it fixes the sea.',
       '', minimum=0, maximum=2**63 - 1, read_only=True),
    _p('ocean.sea_level', DOUBLE, 0.0, 'Height of the mean sea surface in the world frame.', 'm',
       minimum=-1.0e4, maximum=1.0e4, read_only=True),
    _p('ocean.choppiness', DOUBLE, 0.0,
       'Choppy-wave horizontal displacement scale lambda (0 = plain height field).', '',
       minimum=0.0, maximum=2.0, read_only=True),

    # --- regular waves (ocean.spectrum: regular; issue 13) --------------------------------------
    _p('ocean.wave_amplitude', DOUBLE, 0.5, "Regular wave amplitude (ocean.spectrum 'regular').",
       'm', minimum=0.0, maximum=30.0, read_only=True),
    _p('ocean.wave_period', DOUBLE, 8.0, 'Regular wave period (finite-depth dispersion).', 's',
       minimum=0.5, maximum=60.0, read_only=True),
    _p('ocean.wave_direction', DOUBLE, 0.0,
       'Direction the regular wave travels to, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi, read_only=True),
    _p('ocean.wave_phase', DOUBLE, 0.0, 'Regular wave phase: eta = a cos(k.x - w t + phase).',
       'rad', minimum=-2.0 * math.pi, maximum=2.0 * math.pi, read_only=True),
    _p('ocean.wave_components', DOUBLE_ARRAY, (),
       'Further regular waves: [amplitude, period, direction, phase] per wave (m, s, rad, '
       'rad).', '', read_only=True),
    _p('ocean.wave_ramp_time', DOUBLE, 0.0,
       'Ramp-in time of the regular waves, (1 - cos(pi t/T))/2; 0 = full height at once.', 's',
       minimum=0.0, maximum=1.0e4, read_only=True),

    # --- ocean speed (issue 10: recurrence phasors, complex64 transform) ------------------------
    _p('ocean.precision', STRING, 'float32',
       "'float32': phasors advanced by a per-frame rotation (re-anchored from the exact phase "
       "every 64 frames) and a complex64 FFT (heights within ~1e-7 m of exact); 'float64': "
       'exact phases and a complex128 FFT every frame (the thesis).',
       choices=OCEAN_PRECISIONS, read_only=True),

    # --- hull (thesis 2.1, 2.4, 2.6) -----------------------------------------------------------
    _p('ship.mesh', STRING, 'builtin:torus',
       'Simulation mesh: a file trimesh reads, or builtin:torus, builtin:box, builtin:cargo.',
       read_only=True),
    _p('ship.render_mesh', STRING, '',
       "Display mesh moved with the simulated rigid transform; '' = the built-in's own or "
       'ship.mesh.', read_only=True),
    _p('ship.scale', DOUBLE, 1.0, 'Scale applied to mesh coordinates (e.g. 0.01 for cm).', '',
       minimum=0.0, maximum=1.0e6, exclusive_minimum=True, read_only=True),
    _p('ship.box_size', DOUBLE_ARRAY, (10.0, 4.0, 2.0),
       'builtin:box length (x), beam (y) and height (z).', 'm', length=3,
       minimum=0.0, exclusive_minimum=True, read_only=True),
    _p('ship.mass', DOUBLE, 0.0,
       "Total mass; 0 = the built-in's nominal mass (torus 500 kg, cargo 1.2e7 kg, box half "
       'its volume of water).', 'kg', minimum=0.0, read_only=True),
    _p('ship.weights', STRING, '',
       "Painted per-vertex weights (thesis 2.21-2.23): '' = the built-in's default painting "
       "(uniform for files), 'uniform', 'nose_heavy' (builtin:cargo), 'vertex_colors', or a "
       '.txt/.csv/.npy file with one weight in [0, 1] per vertex.', read_only=True),
    _p('ship.initial_position', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial centre-of-mass position (world).', 'm', length=3, minimum=-1.0e7,
       maximum=1.0e7, read_only=True),
    _p('ship.initial_orientation', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial roll, pitch, yaw (fixed-axis x-y-z, REP 103).', 'rad', length=3,
       read_only=True),
    _p('ship.initial_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial centre-of-mass velocity (world).', 'm/s', length=3, minimum=-1.0e6,
       maximum=1.0e6, read_only=True),
    _p('ship.initial_angular_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Initial angular velocity (world).', 'rad/s', length=3, minimum=-1.0e6,
       maximum=1.0e6, read_only=True),
    _p('ship.start_at_equilibrium', BOOL, False,
       'Place the ship at its calm-water equilibrium (x, y and yaw kept) before starting.',
       read_only=True),

    # --- hydrostatic force (thesis 2.3) --------------------------------------------------------
    _p('hydrostatics.method', STRING, 'clipped',
       "'centroid': -rho g d n A at each submerged centroid (thesis 2.19); 'clipped': "
       'triangles cut at the waterline with exact per-piece moments.',
       choices=HYDROSTATICS_METHODS),

    # --- linear seakeeping in the time domain (issue 13; ship_sim/seakeeping/timedomain.py) ----
    _p('hydrodynamics.model', STRING, 'linear',
       "'linear': Cummins' radiation, added mass and linear wave excitation on the "
       'still-water hydrostatics, where a seakeeping database exists (every builtin hull) and '
       "the sea's highest crest stays below the draft, else 'thesis', saying why "
       "(docs/seakeeping.md, 'Validity'); 'thesis': the pressure rho g (eta - z) alone "
       '(thesis 2.19; config/thesis_model.yaml and the thesis presets pin it).',
       choices=('thesis', 'linear'), read_only=True),
    _p('hydrodynamics.froude_krylov', STRING, 'linear',
       "Needs hydrodynamics.model 'linear' (no effect otherwise, saying so): 'linear': the "
       "Froude-Krylov force inside the database's X; 'nonlinear': the incident wave pressure "
       'with its depth decay integrated over the instantaneous wetted surface, the excitation '
       'then the diffraction part alone.', choices=('linear', 'nonlinear'), read_only=True),
    _p('hydrodynamics.roll_damping', DOUBLE, 0.0,
       'Viscous roll damping as a fraction of critical at the roll natural frequency: with '
       "'linear' in its radiation block (critical with the added mass; potential flow gives "
       "only 0.003-0.03), with 'thesis' on a ship with actuators in the vessel's loads "
       "(critical 2 sqrt(C44 I44)); 0 = Ikeda's b1 under roll_damping_method 'ikeda'.", '',
       minimum=0.0, maximum=2.0, read_only=True),
    _p('hydrodynamics.roll_damping_quadratic', DOUBLE, 0.0,
       'Quadratic viscous roll damping, the moment -b2 abs(p) p (p the roll rate); where '
       "hydrodynamics.roll_damping applies; 0 = Ikeda's eddy part under 'ikeda'.",
       'N m s^2/rad^2', minimum=0.0, maximum=1.0e15, read_only=True),

    # --- viscous roll damping from the hull form (issue 13; ship_sim/seakeeping/ikeda.py) -----
    _p('hydrodynamics.roll_damping_method', STRING, 'ikeda',
       "'ikeda': Ikeda's friction + lift (b1) and eddy (b2) parts from the hull form at start-up "
       '(Kawahara, Maekawa & Ikeda 2009), each replaced by roll_damping or '
       "roll_damping_quadratic where that is non-zero; 'given': exactly those two (0 = none). "
       'ship-sim manoeuvring prints both.',
       choices=('given', 'ikeda'), read_only=True),
    _p('hydrodynamics.ikeda_speed', DOUBLE, 0.0,
       "With roll_damping_method 'ikeda': the forward speed of its friction and lift parts.",
       'm/s', minimum=0.0, maximum=100.0, read_only=True),

    # --- clipped hydrostatics at the centroid's price (issue 10) -------------------------------
    _p('hydrostatics.waterline', STRING, 'level',
       "With 'clipped': 'level': one surface sample per triangle, level across it, only the "
       "triangles it crosses clipped (exact in still water, about the centroid rule's cost); "
       "'corners': the surface sampled at every corner, linear between them.",
       choices=HYDROSTATICS_WATERLINES),

    # --- solver (thesis 2.1) -------------------------------------------------------------------
    _p('solver.method', STRING, 'composition4',
       "'leapfrog' (2.13, order 2), 'composition4' (2.14, order 4; 'sixth' is the thesis' "
       "name for it), 'composition6' (order 6).", choices=SOLVER_METHODS),
    _p('solver.frame_rate', DOUBLE, 20.0, 'Frames per simulated second.', 'Hz',
       minimum=0.0, maximum=10000.0, exclusive_minimum=True, read_only=True),
    _p('solver.substeps', INTEGER, 100, 'Solver steps per frame.', '',
       minimum=1, maximum=100000),
    _p('solver.rotation', STRING, 'momentum',
       "'momentum': L += tau dt, omega = I^-1 L (keeps the gyroscopic term); 'thesis': "
       'omega += I^-1 tau dt (2.5).', choices=ROTATION_METHODS),

    # --- solver speed (issue 10: the float32 two-phase triangle sums) --------------------------
    _p('solver.precision', STRING, 'float32',
       "Triangle sums of the pressure load: 'float32': float32 offsets, window heights and "
       'per-block sums, two phases per block of 512 triangles (centroid rule and the '
       "'level' waterline; still water's fully wet rows in float64 closed form; the rigid "
       "state stays float64); 'float64': every sum in float64 (the thesis).",
       choices=SOLVER_PRECISIONS),
    _p('solver.threads', INTEGER, 0,
       'Threads a fleet of ships in one process is stepped on (ship_sim/dynamics/fleet.py: '
       'ships in parallel, each frame one compiled call per ship; read when the Fleet is '
       'made); 0 = one per core. Used '
       "only when every ship's frame has enough work to pay for the hand-over; a single "
       'ship always runs on one thread.', '', minimum=0, maximum=256),

    # --- PID controller (thesis 2.5, 3.4, 4.3) -------------------------------------------------
    _p('pid.enabled', BOOL, False, 'Apply the PID force (2.24) to the centre of mass.'),
    _p('pid.kp', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Proportional gains per world axis (one number = all axes).', 'N/m (N/m/kg normalised)',
       length=3, broadcast=True, minimum=0.0),
    _p('pid.ki', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Integral gains per world axis (one number = all axes).', 'N/(m s)', length=3,
       broadcast=True, minimum=0.0),
    _p('pid.kd', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Derivative gains per world axis (one number = all axes).', 'N s/m', length=3,
       broadcast=True, minimum=0.0),
    _p('pid.mass_normalized', BOOL, False,
       'Multiply the gains by the ship mass (gains become accelerations per error).'),
    _p('pid.target_position', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Target centre-of-mass position (world).', 'm', length=3),
    _p('pid.target_velocity', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'Target centre-of-mass velocity (world).', 'm/s', length=3),
    _p('pid.integral_limit', DOUBLE, 0.0,
       'Anti-windup: clamp each axis of the error integral to +-this; 0 = no limit.', 'm s',
       minimum=0.0),
    _p('pid.trajectory_times', DOUBLE_ARRAY, (),
       'Keyframe times of a target trajectory (increasing); empty = fixed target.', 's',
       minimum=0.0),
    _p('pid.trajectory_positions', DOUBLE_ARRAY, (),
       'Keyframe target positions, x y z per keyframe (linear in between).', 'm'),
    _p('pid.target_timeout', DOUBLE, 0.0,
       'Node: a topic target not refreshed within this much sim time times out '
       '(pid.on_timeout); 0 = never.', 's', minimum=0.0),
    _p('pid.on_timeout', STRING, 'hold',
       "Node: after a target or command timeout 'hold' station where the ship is, or 'stop' "
       '(PID off until the next target).', choices=('hold', 'stop')),
    _p('pid.heading.enabled', BOOL, False, 'Apply a yaw torque steering the heading.'),
    _p('pid.heading.kp', DOUBLE, 0.0, 'Heading proportional gain.', 'N m/rad', minimum=0.0),
    _p('pid.heading.ki', DOUBLE, 0.0, 'Heading integral gain.', 'N m/(rad s)', minimum=0.0),
    _p('pid.heading.kd', DOUBLE, 0.0, 'Heading derivative gain.', 'N m s/rad', minimum=0.0),
    _p('pid.heading.target', DOUBLE, 0.0, 'Target yaw, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi),

    # --- damping (thesis 2.5) ------------------------------------------------------------------
    _p('damping.angular', DOUBLE, 0.0,
       'Fraction of omega removed each solver step (thesis: 0.001 is already strong).', '',
       minimum=0.0, maximum=1.0, exclusive_minimum=False),
    _p('damping.linear', DOUBLE, 0.0,
       'Linear velocity damping rate c (v decays as exp(-c t)).', '1/s',
       minimum=0.0, maximum=1.0e4),

    # --- frames and TF (REP 105; ship_sim/ros/frames.py) ---------------------------------------
    _p('frame_id', STRING, 'odom',
       'Fixed frame of pose, odom and the sea (ENU, fixed to the sea; REP 103/105).'),
    _p('child_frame_id', STRING, 'base_link',
       "The ship's frame: the hull's mesh origin, x bow, y port, z up (REP 105)."),
    _p('center_of_mass_frame_id', STRING, 'center_of_mass',
       'Child of child_frame_id at the centre of mass; the wrench is stamped in it.'),
    _p('publish_tf', BOOL, True,
       'Publish /tf (odom -> base_link) and the latched /tf_static (needs tf2_msgs).',
       read_only=True),

    # --- node and outputs (ROS 2) --------------------------------------------------------------
    _p('real_time_factor', DOUBLE, 1.0,
       'Simulated seconds per wall second; 0 = as fast as possible.', '',
       minimum=0.0, maximum=1000.0),
    _p('publish_clock', BOOL, True, 'Publish /clock (simulation time); false with use_sim_time '
       'true: follow an external /clock instead.', read_only=True),
    _p('publish_rate', DOUBLE, 0.0,
       'Rate of pose/twist/odom/wrench; 0 = every frame.', 'Hz', minimum=0.0, maximum=10000.0),
    _p('wave_height_rate', DOUBLE, 2.0, 'Rate of the wave_height grid; 0 = never.', 'Hz',
       minimum=0.0, maximum=1000.0),
    _p('hull_rate', DOUBLE, 1.0, 'Rate of the hull marker; 0 = never.', 'Hz',
       minimum=0.0, maximum=1000.0),
    _p('status_period', DOUBLE, 1.0, 'Seconds between status log lines; 0 = none.', 's',
       minimum=0.0, maximum=3600.0),
    _p('diagnostics_period', DOUBLE, 1.0,
       'Seconds between /diagnostics status messages; 0 = none.', 's',
       minimum=0.0, maximum=3600.0),
    _p('on_instability', STRING, 'pause',
       "What to do when the state becomes non-finite or absurd: 'hold' the last good state, "
       "'reset', or 'pause'.", choices=INSTABILITY_ACTIONS),

    # --- 3-D view: the sea around the ship (ship_sim/io/sea_view.py, docs/viewer.md) ----------
    _p('sea_view.rate', DOUBLE, 2.0,
       "Rate of the 'sea' marker (the sea around the ship, coloured by height); 0 = never.",
       'Hz', minimum=0.0, maximum=1000.0),
    _p('sea_view.size', DOUBLE, 50.0,
       "Side of the square of sea drawn around the ship ('sea' marker, Rerun output).", 'm',
       minimum=0.0, maximum=1.0e5, exclusive_minimum=True),
    _p('sea_view.resolution', DOUBLE, 0.0,
       'Vertex spacing of the drawn sea, rounded to whole ocean cells; 0 = one cell.', 'm',
       minimum=0.0, maximum=1.0e4),
    _p('rerun_path', STRING, '',
       'Write a Rerun recording (.rrd: hull, sea, trajectory, forces) to this file; '
       "'' = none (needs the viewer extra).", read_only=True),

    # --- vessel commands over ROS (ship_sim/ros/commands.py, issue 11) ------------------------
    _p('command_timeout', DOUBLE, 1.0,
       'Node: cmd_vel and actuator commands not refreshed within this much sim time time out '
       '(pid.on_timeout); 0 = never.', 's', minimum=0.0, maximum=1.0e6),
    _p('cmd_vel_stamped', BOOL, True,
       "Node: 'cmd_vel' is geometry_msgs/TwistStamped (in child_frame_id); false: plain Twist.",
       read_only=True),

    # --- IMO MSC.137(76) manoeuvres as ship-sim run scenarios (ship_sim/vessel/manoeuvres.py) --
    _p('manoeuvre.kind', STRING, 'none',
       "Offline runs: 'turning_circle' (rudder held from manoeuvre.start_time) or 'zigzag' "
       '(rudder reversed at each manoeuvre.check_angle of heading change); figures in '
       'summary.json.', choices=('none', 'turning_circle', 'zigzag'), read_only=True),
    _p('manoeuvre.rudder_angle', DOUBLE, math.radians(35.0),
       'Rudder angle of the manoeuvre (> 0: counter-clockwise seen from above, a turn to '
       'starboard).', 'rad', minimum=-0.5 * math.pi, maximum=0.5 * math.pi, read_only=True),
    _p('manoeuvre.check_angle', DOUBLE, math.radians(10.0),
       'Zig-zag: heading change at which the rudder is reversed.', 'rad',
       minimum=0.0, maximum=math.pi, exclusive_minimum=True, read_only=True),
    _p('manoeuvre.start_time', DOUBLE, 20.0,
       'Sim time of the rudder execute (straight approach before it).', 's',
       minimum=0.0, maximum=1.0e6, read_only=True),
    _p('manoeuvre.thrust', DOUBLE, 1.0,
       'Thrust of the main propellers (thrusters along the bow axis) as a fraction of their '
       'maximum, held through the manoeuvre.', '', minimum=0.0, maximum=1.0, read_only=True),

    # --- simulated sensors (ship_sim/sensors/) -------------------------------------------------
    _p('imu.enabled', BOOL, False,
       "Publish a simulated IMU on 'imu' (sensor_msgs/Imu).", read_only=True),
    _p('imu.rate', DOUBLE, 20.0, 'IMU sample rate (at most solver.frame_rate).', 'Hz',
       minimum=0.0, maximum=10000.0, exclusive_minimum=True),
    _p('imu.mount_point', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'IMU position on the hull (model frame, mesh coordinates after ship.scale).', 'm',
       length=3, minimum=-1.0e6, maximum=1.0e6),
    _p('imu.gyro_noise_density', DOUBLE, 1.7e-4,
       'Gyro white-noise density (sigma = density * sqrt(rate)).', 'rad/s/sqrt(Hz)',
       minimum=0.0, maximum=1.0e3),
    _p('imu.gyro_bias_random_walk', DOUBLE, 2.0e-5,
       'Gyro bias random walk (bias step = this * sqrt(1/rate) per sample).',
       'rad/s^2/sqrt(Hz)', minimum=0.0, maximum=1.0e3),
    _p('imu.accel_noise_density', DOUBLE, 2.0e-3,
       'Accelerometer white-noise density (sigma = density * sqrt(rate)).', 'm/s^2/sqrt(Hz)',
       minimum=0.0, maximum=1.0e3),
    _p('imu.accel_bias_random_walk', DOUBLE, 3.0e-4,
       'Accelerometer bias random walk (bias step = this * sqrt(1/rate) per sample).',
       'm/s^3/sqrt(Hz)', minimum=0.0, maximum=1.0e3),
    _p('imu.frame_id', STRING, 'imu_link',
       'Frame of the IMU: the body axes at imu.mount_point.'),
    _p('gps.enabled', BOOL, False,
       "Publish a simulated GNSS receiver on 'gps/fix' and 'gps/vel'.", read_only=True),
    _p('gps.rate', DOUBLE, 5.0, 'GNSS fix rate (at most solver.frame_rate).', 'Hz',
       minimum=0.0, maximum=10000.0, exclusive_minimum=True),
    _p('gps.mount_point', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'GNSS antenna position on the hull (model frame, mesh coordinates after ship.scale).',
       'm', length=3, minimum=-1.0e6, maximum=1.0e6),
    _p('gps.datum', DOUBLE_ARRAY, (0.0, 0.0, 0.0),
       'WGS-84 latitude (deg), longitude (deg) and altitude (m) of the world origin (ENU).',
       '', length=3),
    _p('gps.horizontal_noise', DOUBLE, 1.0,
       'Standard deviation of the east and north position noise.', 'm',
       minimum=0.0, maximum=1.0e6),
    _p('gps.vertical_noise', DOUBLE, 2.0, 'Standard deviation of the up position noise.', 'm',
       minimum=0.0, maximum=1.0e6),
    _p('gps.velocity_noise', DOUBLE, 0.05,
       'Standard deviation of each ENU velocity axis.', 'm/s', minimum=0.0, maximum=1.0e6),
    _p('gps.frame_id', STRING, 'gps_link',
       'Frame of the GNSS antenna: the body axes at gps.mount_point.'),
    _p('sensors.seed', INTEGER, 0,
       'Seed of the IMU and GNSS noise (same seed, same samples).', '',
       minimum=0, maximum=2**63 - 1, read_only=True),

    # --- vessel: actuators, allocation, manoeuvring resistance, wind, current (ship_sim/vessel/)
    _p('control.mode', STRING, 'auto',
       "'auto' = 'actuators' when the hull has actuators (every builtin hull), else 'force' "
       "(a mesh file without vessel.actuators; logged); 'actuators': controllers -> thrust "
       "allocation -> thrusters and rudders, with resistance, wind and current; 'force': the "
       'PID force at the centre of mass (the thesis; config/thesis_model.yaml pins it).',
       choices=CONTROL_MODES, read_only=True),
    _p('vessel.actuators', STRING, '',
       "Actuators as a YAML/JSON list (docs/vessel.md); '' = the builtin hull's defaults, "
       "'[]' = none.", read_only=True),
    _p('vessel.form_factor', DOUBLE, 0.2,
       'Form factor k of the ITTC-57 surge resistance (1 + k) C_F.', '',
       minimum=0.0, maximum=5.0),
    _p('vessel.kinematic_viscosity', DOUBLE, 1.1883e-6,
       'Kinematic viscosity of the water (ITTC sea water at 15 C).', 'm^2/s',
       minimum=0.0, maximum=1.0, exclusive_minimum=True),
    _p('vessel.wetted_area', DOUBLE, 0.0,
       'Wetted area S of the surge resistance; 0 = from the mesh at the calm-water draft.',
       'm^2', minimum=0.0, maximum=1.0e8),
    _p('vessel.waterline_length', DOUBLE, 0.0,
       'Length of the Reynolds number; 0 = the waterline length from the mesh.', 'm',
       minimum=0.0, maximum=1.0e5),
    _p('vessel.resistance_curve_speeds', DOUBLE_ARRAY, (),
       'Speeds of a user surge resistance curve (replaces ITTC-57); empty = none.', 'm/s'),
    _p('vessel.resistance_curve_forces', DOUBLE_ARRAY, (),
       'Resistances at those speeds (increasing).', 'N'),
    _p('vessel.crossflow_drag', DOUBLE, 0.8,
       'Cross-flow drag coefficient C_D of the sway/yaw strips (Faltinsen 10.7).', '',
       minimum=0.0, maximum=10.0),
    _p('vessel.current_speed', DOUBLE, 0.0, 'Uniform current speed.', 'm/s',
       minimum=0.0, maximum=20.0),
    _p('vessel.current_direction', DOUBLE, 0.0,
       'Direction the current flows to, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi),
    _p('vessel.wind_from_ocean', BOOL, True,
       'Wind on the ship = ocean.wind_speed and ocean.wind_direction; false = the two below.'),
    _p('vessel.wind_speed', DOUBLE, 0.0,
       'Wind speed on the ship when vessel.wind_from_ocean is false.', 'm/s',
       minimum=0.0, maximum=100.0),
    _p('vessel.wind_direction', DOUBLE, 0.0,
       'Direction that wind travels to, counter-clockwise from +x.', 'rad',
       minimum=-2.0 * math.pi, maximum=2.0 * math.pi),
    _p('vessel.wind_coefficients', DOUBLE_ARRAY, (0.7, 0.9),
       'Wind force coefficients [c_x, c_y] on the frontal and lateral above-water areas.', '',
       length=2, minimum=0.0, maximum=5.0),
    _p('vessel.air_density', DOUBLE, 1.225, 'Density of the air.', 'kg/m^3',
       minimum=0.0, maximum=10.0),
    _p('vessel.velocity_time_constant', DOUBLE, 5.0,
       'Time constant of the velocity loop (surge, sway, yaw rate).', 's',
       minimum=0.0, maximum=1.0e4, exclusive_minimum=True),
    _p('vessel.station_period', DOUBLE, 60.0,
       'Natural period of the station-keeping position/heading loop used when pid.enabled / '
       'pid.heading.enabled are false (critically damped).', 's',
       minimum=0.0, maximum=1.0e5, exclusive_minimum=True),
    # --- vessel: linear hull manoeuvring derivatives (issue 11; ship_sim/vessel/resistance.py)
    _p('vessel.linear_derivatives', BOOL, True,
       'Linear hull lift from drift and yaw rate (Clarke et al. 1983 derivatives) on top of '
       'the cross-flow drag; false = cross-flow drag only.'),
    _p('vessel.derivative_yv', DOUBLE, 0.0,
       "Y'_v (prime system, 1/2 rho L^2 U; about midship); 0 = Clarke et al. (1983) from L, "
       'B, T, C_B.', '', minimum=-1.0, maximum=1.0),
    _p('vessel.derivative_yr', DOUBLE, 0.0,
       "Y'_r (1/2 rho L^3 U); 0 = Clarke et al. (1983).", '', minimum=-1.0, maximum=1.0),
    _p('vessel.derivative_nv', DOUBLE, 0.0,
       "N'_v (1/2 rho L^3 U); 0 = Clarke et al. (1983).", '', minimum=-1.0, maximum=1.0),
    _p('vessel.derivative_nr', DOUBLE, 0.0,
       "N'_r (1/2 rho L^4 U); 0 = Clarke et al. (1983).", '', minimum=-1.0, maximum=1.0),
)

PARAMETERS_BY_NAME: dict[str, ParameterSpec] = {p.name: p for p in PARAMETERS}
DEFAULTS: dict[str, Any] = {p.name: p.coerce(p.default) for p in PARAMETERS}
