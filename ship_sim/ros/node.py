"""The ROS 2 node: a thin adapter over :class:`ship_sim.dynamics.simulation.Simulation`.

Parameters in (every entry of ``ship_sim.config.PARAMETERS``), messages out (the topic
contract in TEAM.md, numbers from :mod:`ship_sim.ros.telemetry`), targets in.  A steady-clock timer
at ``solver.frame_rate`` does all the work: it applies the latest validated target, advances
as many frames as wall time x ``real_time_factor`` asks for (each frame one compiled call) and
publishes.  Subscriptions only store the latest validated target.

Run it with ``ship_sim_node [--ros-args --params-file F -p name:=value]``; compose it by
constructing :class:`ShipSimNode` objects (``context``, ``namespace``, ``parameter_overrides``,
``cli_args``) and adding them to one executor.
"""
from __future__ import annotations

import math
import sys
import time
from typing import Any, Callable, Optional, Sequence

from builtin_interfaces.msg import Time
from diagnostic_msgs.msg import DiagnosticArray, DiagnosticStatus, KeyValue
from geometry_msgs.msg import Point, PoseStamped, Twist, TwistStamped, WrenchStamped
from nav_msgs.msg import MapMetaData, Odometry
import numpy as np
from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterValue, SetParametersResult)
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.exceptions import ParameterNotDeclaredException
from rclpy.executors import ExternalShutdownException
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.qos import DurabilityPolicy, HistoryPolicy, QoSProfile, ReliabilityPolicy
from rosgraph_msgs.msg import Clock as ClockMsg
from sensor_msgs.msg import Image
from std_srvs.srv import SetBool, Trigger
from visualization_msgs.msg import Marker

from ship_sim.config import (BOOL, Config, DOUBLE, DOUBLE_ARRAY, INTEGER, Parameter as Spec,
                             PARAMETERS, PARAMETERS_BY_NAME, STRING)
from ship_sim.errors import InstabilityError, ParameterError, ShipSimError
from ship_sim.ros import telemetry

try:  # a real ROS install has tf2_msgs; the ros-jazzy-* wheels do not
    from geometry_msgs.msg import TransformStamped
    from tf2_msgs.msg import TFMessage
except ImportError:  # pragma: no cover - depends on the installation
    TFMessage = None

NODE_NAME = 'ship_sim'

# QoS (README "The ROS 2 node"): state topics reliable + volatile, depth 10 -- a default
# subscriber, RViz and `ros2 bag record` all connect.  Geometry that changes rarely (grid
# info, hull) is latched: transient local, so a late subscriber gets the last message.
# Target subscriptions are best effort: they accept reliable and best-effort publishers.
STATE_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.RELIABLE,
                       durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
LATCHED_QOS = QoSProfile(depth=1, reliability=ReliabilityPolicy.RELIABLE,
                         durability=DurabilityPolicy.TRANSIENT_LOCAL,
                         history=HistoryPolicy.KEEP_LAST)
TARGET_QOS = QoSProfile(depth=10, reliability=ReliabilityPolicy.BEST_EFFORT,
                        durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)
TF_QOS = QoSProfile(depth=100, reliability=ReliabilityPolicy.RELIABLE,
                    durability=DurabilityPolicy.VOLATILE, history=HistoryPolicy.KEEP_LAST)

_ROS_TYPES = {
    DOUBLE: Parameter.Type.DOUBLE,
    INTEGER: Parameter.Type.INTEGER,
    BOOL: Parameter.Type.BOOL,
    STRING: Parameter.Type.STRING,
    DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
}

# Share of one timer period the stepping loop may use before it returns to the executor
# (services, parameter sets and subscriptions run in between).
STEP_BUDGET = 0.8
# More than this many frames behind schedule at the end of a tick = cannot keep pace: the
# schedule is restarted (simulated time falls behind, it never jumps) and a warning is logged.
MAX_LAG_FRAMES = 2
WARN_PERIOD = 5.0  # s, throttle of repeated warnings
# Parameters that set a PID target: changing one replaces a target that came on a topic.
TARGET_PARAMETERS = frozenset({'pid.target_position', 'pid.target_velocity',
                               'pid.heading.target', 'pid.trajectory_times',
                               'pid.trajectory_positions'})
# Parameters rclpy itself declares on every node.
RCLPY_PARAMETERS = ('use_sim_time', 'start_type_description_service')


def ros_value(spec: Spec, value: Any) -> Any:
    """A coerced config value as the Python value rclpy stores (lists for arrays)."""
    return [float(v) for v in value] if spec.kind == DOUBLE_ARRAY else value


def canonical_parameter(parameter: Parameter) -> Parameter:
    """``parameter`` with its value coerced to the table's type (YAML ``1000`` -> ``1000.0``).

    Values the table refuses are returned unchanged, so the on-set callback reports them.
    """
    spec = PARAMETERS_BY_NAME.get(parameter.name)
    if spec is None or parameter.type_ == Parameter.Type.NOT_SET:
        return parameter
    try:
        value = spec.coerce(_plain(parameter.value))
    except ParameterError:
        return parameter
    return Parameter(parameter.name, _ROS_TYPES[spec.kind], ros_value(spec, value))


def _plain(value: Any) -> Any:
    return list(value) if hasattr(value, 'tolist') or isinstance(value, tuple) else value


def parameter_descriptor(spec: Spec) -> ParameterDescriptor:
    """The final descriptor of a table entry: type, description with unit, range, read-only."""
    unit = f' [{spec.unit}]' if spec.unit else ''
    descriptor = ParameterDescriptor(
        name=spec.name, type=_ROS_TYPES[spec.kind].value, description=spec.description + unit,
        read_only=spec.read_only)
    constraints = []
    if spec.choices:
        constraints.append('one of: ' + ', '.join(spec.choices))
    if spec.kind == DOUBLE_ARRAY and spec.length:
        constraints.append(f'{spec.length} numbers')
    if spec.minimum is not None or spec.maximum is not None:
        constraints.append(spec.describe_range() + (f' {spec.unit}' if spec.unit else ''))
    descriptor.additional_constraints = '; '.join(constraints)
    if spec.kind == DOUBLE and (spec.minimum is not None or spec.maximum is not None):
        descriptor.floating_point_range = [FloatingPointRange(
            from_value=float(-sys.float_info.max if spec.minimum is None else spec.minimum),
            to_value=float(sys.float_info.max if spec.maximum is None else spec.maximum))]
    if spec.kind == INTEGER and (spec.minimum is not None or spec.maximum is not None):
        descriptor.integer_range = [IntegerRange(
            from_value=int(-2**63 if spec.minimum is None else spec.minimum),
            to_value=int(2**63 - 1 if spec.maximum is None else spec.maximum), step=1)]
    return descriptor


def _parameter_value(spec: Spec, value: Any) -> ParameterValue:
    return Parameter(spec.name, _ROS_TYPES[spec.kind],
                     ros_value(spec, value)).get_parameter_value()


def parameter_overrides(config: Config, only_changed: bool = True) -> list[Parameter]:
    """``config`` as rclpy ``parameter_overrides`` (to build a node from a Config)."""
    return [Parameter(spec.name, _ROS_TYPES[spec.kind], ros_value(spec, config[spec.name]))
            for spec in PARAMETERS
            if not only_changed or config[spec.name] != spec.coerce(spec.default)]


def parameter_table() -> str:
    """The README's parameter table (Markdown), generated from ``PARAMETERS``."""
    rows = ['| parameter | type | default | unit | range | change | description |',
            '|---|---|---|---|---|---|---|']
    for spec in PARAMETERS:
        default = spec.coerce(spec.default)
        if spec.kind == DOUBLE_ARRAY:
            default = '[' + ', '.join(f'{v:g}' for v in default) + ']'
        elif spec.kind == STRING:
            default = f"'{default}'"
        elif spec.kind == BOOL:
            default = str(default).lower()
        limits = ', '.join(spec.choices) if spec.choices else spec.describe_range()
        description = spec.description.replace('|', '/')
        rows.append(f'| `{spec.name}` | {spec.kind} | {default} | {spec.unit} | {limits} | '
                    f"{'read-only' if spec.read_only else 'live'} | {description} |")
    return '\n'.join(rows)


def stamp(seconds: float) -> Time:
    """``builtin_interfaces/Time`` of a simulation time (s)."""
    nanoseconds = int(round(seconds * 1e9))
    return Time(sec=nanoseconds // 1_000_000_000, nanosec=nanoseconds % 1_000_000_000)


def crossed(previous: float, current: float, rate: float) -> bool:
    """Whether a publishing instant k / rate (s) lies in (previous, current]."""
    return math.floor(current * rate + 1e-9) > math.floor(previous * rate + 1e-9)


class Pacer:
    """Frames due so that simulated time follows wall time x real-time factor.

    The schedule is anchored at (wall time, frame); :meth:`restart` re-anchors it (on start,
    un-pause, reset, a new real-time factor, or when the simulation cannot keep pace), so
    simulated time never jumps and a lag is never paid back in a burst.
    """

    def __init__(self, frame_rate: float, real_time_factor: float) -> None:
        self.frame_rate = float(frame_rate)
        self.real_time_factor = float(real_time_factor)
        self._wall = 0.0
        self._frame = 0

    def restart(self, wall: float, frame: int) -> None:
        self._wall, self._frame = float(wall), int(frame)

    def due(self, wall: float, frame: int) -> int:
        """Frames to step now (0 when ahead); unbounded when real_time_factor is 0."""
        if self.real_time_factor == 0.0:
            return sys.maxsize
        scheduled = self._frame + math.floor(
            (wall - self._wall) * self.real_time_factor * self.frame_rate + 1e-9)
        return max(0, scheduled - frame)

    def achieved(self, wall: float, frame: int) -> float:
        """Simulated seconds per wall second since the last :meth:`restart` (0 at that instant)."""
        elapsed = wall - self._wall
        return (frame - self._frame) / self.frame_rate / elapsed if elapsed > 0.0 else 0.0


class ShipSimNode(Node):
    """The ship simulation as a composable rclpy node (default name ``ship_sim``)."""

    def __init__(self, node_name: str = NODE_NAME, *,
                 simulation_factory: Optional[Callable[[Config], Any]] = None,
                 **node_kwargs: Any) -> None:
        """Declare the parameters, build the Simulation, create topics, services and timer.

        ``node_kwargs`` go to :class:`rclpy.node.Node` (``context``, ``namespace``,
        ``parameter_overrides``, ``cli_args``, ...).  Raises
        :class:`~ship_sim.errors.ShipSimError` (one sentence) for a bad configuration.
        """
        super().__init__(node_name, **node_kwargs)
        try:
            self.config = self._declare_parameters()
            if simulation_factory is None:
                from ship_sim.dynamics.simulation import Simulation
                simulation_factory = Simulation
            self.simulation = simulation_factory(self.config)
        except BaseException:
            self.destroy_node()
            raise
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.paused = False
        self.rejected_targets = 0
        self.rejected_parameters = 0
        self.lag_events = 0
        self._topic_target_wall: Optional[float] = None
        self._pending_target: Optional[dict] = None
        self._instability: Optional[str] = None
        self._last_good_state = self.simulation.state
        self._status_wall = self._now()
        self._status_sim = self.simulation.state.time
        self._achieved_rtf = 0.0
        self._frame_cost = 0.0  # s, exponential average of one step() call
        self._publish_cost = 0.0  # s, exponential average of one frame's state publishing
        # wall and CPU (this thread) seconds spent stepping and publishing, for benchmarks
        self.totals = {'frames': 0, 'step_seconds': 0.0, 'step_cpu_seconds': 0.0,
                       'publish_seconds': 0.0}
        self._hull_marker: Optional[Marker] = None

        self.add_pre_set_parameters_callback(self._pre_set_parameters)
        self.add_on_set_parameters_callback(self._on_set_parameters)
        self.add_post_set_parameters_callback(self._post_set_parameters)

        self._pose_pub = self.create_publisher(PoseStamped, 'pose', STATE_QOS)
        self._twist_pub = self.create_publisher(Twist, 'twist', STATE_QOS)
        self._odom_pub = self.create_publisher(Odometry, 'odom', STATE_QOS)
        self._wrench_pub = self.create_publisher(WrenchStamped, 'wrench', STATE_QOS)
        self._wave_pub = self.create_publisher(Image, 'wave_height', STATE_QOS)
        self._wave_info_pub = self.create_publisher(MapMetaData, 'wave_height/info', LATCHED_QOS)
        self._hull_pub = self.create_publisher(Marker, 'hull', LATCHED_QOS)
        self._diagnostics_pub = self.create_publisher(DiagnosticArray, '/diagnostics', STATE_QOS)
        self._clock_pub = (self.create_publisher(ClockMsg, '/clock', STATE_QOS)
                           if self.config['publish_clock'] else None)
        if TFMessage is not None:
            self._tf_pub = self.create_publisher(TFMessage, '/tf', TF_QOS)
        else:
            self._tf_pub = None
            self.get_logger().info('tf2_msgs is not installed: not publishing /tf '
                                   '(odom carries the same transform).')

        self.create_subscription(PoseStamped, 'target_pose', self._on_target_pose, TARGET_QOS)
        self.create_subscription(Twist, 'target_velocity', self._on_target_velocity, TARGET_QOS)
        self.create_subscription(TwistStamped, 'target_velocity_stamped',
                                 self._on_target_velocity_stamped, TARGET_QOS)

        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/set_paused', self._on_set_paused)
        self.create_service(Trigger, '~/step', self._on_step)
        self.create_service(Trigger, '~/find_equilibrium', self._on_find_equilibrium)

        frame_rate = self.config['solver.frame_rate']
        self._period = 1.0 / frame_rate
        self._pacer = Pacer(frame_rate, self.config['real_time_factor'])
        self._publish_wave_info()
        self._publish_frame(self.simulation.state, force=True)
        self._pacer.restart(self._now(), self.simulation.state.frame)
        self._timer = self.create_timer(self._period, self._on_timer, clock=self._steady)
        state = self.simulation.state
        self.get_logger().info(
            f"simulating {self.config['ship.mesh']} on the {self.config['ocean.spectrum']} sea "
            f"at {frame_rate:g} fps x {self.config['solver.substeps']} substeps, real-time "
            f"factor {self.config['real_time_factor']:g}; start "
            f'{_fmt_vector(state.position)} m.')

    # ---------------------------------------------------------------- parameters
    def _declare_parameters(self) -> Config:
        """Declare every table entry; values from overrides/params files, coerced by Config.

        Parameters are first declared with dynamic typing, so a YAML ``1000`` for a double or
        ``[0, 0, 1]`` for a double array is accepted deliberately; the values then go through
        :class:`Config` (one sentence on refusal) and each parameter gets its final, typed
        descriptor with the coerced value.
        """
        values = {}
        for spec in PARAMETERS:
            declared = self.declare_parameter(
                spec.name, ros_value(spec, spec.coerce(spec.default)),
                ParameterDescriptor(dynamic_typing=True, description=spec.description))
            if declared.type_ != Parameter.Type.NOT_SET:
                values[spec.name] = _plain(declared.value)
        # rclpy silently ignores overrides nobody declares: name the typos once.
        overrides = getattr(self, '_parameter_overrides', {})
        unknown = sorted(name for name in overrides if name not in PARAMETERS_BY_NAME
                         and name not in RCLPY_PARAMETERS
                         and not name.startswith('qos_overrides.'))
        if unknown:
            self.get_logger().warning(
                'ignoring unknown parameters ' + ', '.join(f"'{name}'" for name in unknown)
                + ' (not in ship_sim.config.PARAMETERS).')
        config = Config(values)
        for spec in PARAMETERS:
            self.set_descriptor(spec.name, parameter_descriptor(spec),
                                _parameter_value(spec, config[spec.name]))
        return config

    def set_parameters(self, parameter_list: list[Parameter]) -> list[SetParametersResult]:
        """rclpy's ``set_parameters``; each refusal is counted and warned about (throttled)."""
        try:
            results = super().set_parameters(parameter_list)
        except ParameterNotDeclaredException as error:  # an unknown name: counted, re-raised
            self._count_refusal(SetParametersResult(successful=False, reason=str(error)))
            raise
        for result in results:
            self._count_refusal(result)
        return results

    def set_parameters_atomically(self, parameter_list: list[Parameter]
                                  ) -> SetParametersResult:
        """rclpy's ``set_parameters_atomically`` (the parameter services call it); counted."""
        try:
            result = super().set_parameters_atomically(parameter_list)
        except ParameterNotDeclaredException as error:
            self._count_refusal(SetParametersResult(successful=False, reason=str(error)))
            raise
        return self._count_refusal(result)

    def _count_refusal(self, result: SetParametersResult) -> SetParametersResult:
        if not result.successful:
            self.rejected_parameters = getattr(self, 'rejected_parameters', 0) + 1
            self.get_logger().warning(
                f'parameter set refused: {result.reason} ({self.rejected_parameters} refused '
                'parameter sets so far)', throttle_duration_sec=WARN_PERIOD)
        return result

    def _pre_set_parameters(self, parameters: list[Parameter]) -> list[Parameter]:
        return [canonical_parameter(parameter) for parameter in parameters]

    def _changes(self, parameters: Sequence[Parameter]) -> dict[str, Any]:
        return {p.name: _plain(p.value) for p in parameters if p.name in PARAMETERS_BY_NAME}

    def _on_set_parameters(self, parameters: list[Parameter]) -> SetParametersResult:
        """Validate the whole change (types, NaN, ranges, consistency, read-only); no effects."""
        changes = self._changes(parameters)
        if not changes:
            return SetParametersResult(successful=True)
        try:
            new_config = self.config.replace(changes)
        except ParameterError as error:
            return SetParametersResult(successful=False, reason=str(error))
        for name in sorted(self.config.changed(new_config)):
            if PARAMETERS_BY_NAME[name].read_only:
                return SetParametersResult(
                    successful=False,
                    reason=f"parameter '{name}' is read-only while the node runs (it needs a "
                           'rebuild of the ocean or the hull); restart the node to change it.')
        return SetParametersResult(successful=True)

    def _post_set_parameters(self, parameters: list[Parameter]) -> None:
        changes = self._changes(parameters)
        if not changes:
            return
        new_config = self.config.replace(changes)
        changed = self.config.changed(new_config)
        if not changed:
            return
        try:
            self.simulation.apply_config(new_config)
        except ShipSimError as error:  # validated above; should not happen
            self.get_logger().error(f'parameter change not applied: {error}')
            return
        self.config = new_config
        if 'real_time_factor' in changed:
            self._pacer.real_time_factor = new_config['real_time_factor']
            self._pacer.restart(self._now(), self.simulation.state.frame)
        if changed & TARGET_PARAMETERS and self._topic_target_wall is not None:
            self._clear_topic_targets()  # the newer parameter target wins over a topic one
        self._instability = None  # a held, unstable run may continue with the new values
        self.get_logger().info('parameters set: ' + ', '.join(
            f'{name}={new_config[name]!r}' for name in sorted(changed)))

    # ---------------------------------------------------------------- targets
    def _reject(self, error: ShipSimError) -> None:
        self.rejected_targets += 1
        self.get_logger().warning(
            f'{error} (ignored; {self.rejected_targets} rejected targets so far)',
            throttle_duration_sec=WARN_PERIOD)

    def _on_target_pose(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        try:
            target = telemetry.check_pose_target(
                (p.x, p.y, p.z), (q.x, q.y, q.z, q.w), msg.header.frame_id,
                self.config['frame_id'])
        except ShipSimError as error:
            self._reject(error)
            return
        pending = dict(self._pending_target or {})
        pending['position'] = target.position
        pending['yaw'] = target.yaw
        self._store_target(pending)

    def _on_target_velocity(self, msg: Twist) -> None:
        self._velocity_target(msg, None)

    def _on_target_velocity_stamped(self, msg: TwistStamped) -> None:
        self._velocity_target(msg.twist, msg.header.frame_id)

    def _velocity_target(self, twist: Twist, frame: Optional[str]) -> None:
        v, w = twist.linear, twist.angular
        try:
            velocity = telemetry.check_velocity_target(
                (v.x, v.y, v.z), (w.x, w.y, w.z), frame, self.config['frame_id'])
        except ShipSimError as error:
            self._reject(error)
            return
        pending = dict(self._pending_target or {})
        pending['velocity'] = velocity
        self._store_target(pending)

    def _store_target(self, pending: dict) -> None:
        self._pending_target = pending
        self._topic_target_wall = self._now()
        if not self.config['pid.enabled']:
            self.get_logger().warning('target received but pid.enabled is false: it has no '
                                      'effect until the PID is enabled.',
                                      throttle_duration_sec=WARN_PERIOD)

    def _apply_targets(self, wall: float) -> None:
        """Apply the latest topic target, or drop it after ``pid.target_timeout``."""
        pending, self._pending_target = self._pending_target, None
        if pending:
            yaw = pending.get('yaw') if self.config['pid.heading.enabled'] else None
            self.simulation.set_target(position=pending.get('position'),
                                       velocity=pending.get('velocity'), yaw=yaw)
        timeout = self.config['pid.target_timeout']
        if (timeout > 0.0 and self._topic_target_wall is not None
                and wall - self._topic_target_wall > timeout):
            self._clear_topic_targets()
            self.get_logger().warning(
                f'topic target not refreshed within pid.target_timeout = {timeout:g} s: back to '
                'the parameter targets.', throttle_duration_sec=WARN_PERIOD)

    def _clear_topic_targets(self) -> None:
        """Back to the parameter targets (fixed or keyframed), keeping the motion."""
        self._pending_target = None
        self._topic_target_wall = None
        clear = getattr(self.simulation, 'clear_targets', None)
        if clear is not None:
            clear()
            return
        # Simulation.reset() drops the set_target overrides; restore() brings the motion back.
        snapshot = self.simulation.snapshot()
        self.simulation.reset()
        self.simulation.restore(snapshot)

    # ---------------------------------------------------------------- stepping
    def _now(self) -> float:
        return self._steady.now().nanoseconds * 1e-9

    def _on_timer(self) -> None:
        wall = self._now()
        if not self.paused and self._instability is None:
            self._apply_targets(wall)
            self._advance(wall)
        if self.config['status_period'] > 0.0 and (
                wall - self._status_wall >= self.config['status_period']):
            self._report_status(wall)

    def _advance(self, wall: float) -> None:
        due = self._pacer.due(wall, self.simulation.state.frame)
        if due <= 0:
            return
        budget_end = time.perf_counter() + STEP_BUDGET * self._period
        stepped = 0
        while stepped < due:
            if not self._step_one():
                return
            stepped += 1
            if time.perf_counter() >= budget_end:
                break
        if self._pacer.real_time_factor == 0.0:
            return
        behind = self._pacer.due(self._now(), self.simulation.state.frame)
        if behind > MAX_LAG_FRAMES:
            self.lag_events += 1
            # measured over the schedule that just failed (the status line's figure may be
            # stale, or never computed with status_period 0)
            achieved = self._pacer.achieved(self._now(), self.simulation.state.frame)
            self._pacer.restart(self._now(), self.simulation.state.frame)
            self.get_logger().warning(
                f'cannot keep pace with real_time_factor {self._pacer.real_time_factor:g}: one '
                f'frame costs {1e3 * self._frame_cost:.1f} ms of compute, '
                f'{1e3 * self._period / self._pacer.real_time_factor:.1f} ms of wall time '
                'allowed; simulated time falls behind (achieved real-time factor '
                f'{achieved:.2f}).', throttle_duration_sec=WARN_PERIOD)

    def _step_one(self) -> bool:
        """Advance one frame and publish; False when the state became unusable."""
        previous = self.simulation.state
        snapshot = self.simulation.snapshot()
        started, started_cpu = time.perf_counter(), time.thread_time()
        try:
            state = self.simulation.step(1)
            problem = _unusable(state)
        except InstabilityError as error:
            state, problem = None, str(error)
        elapsed = time.perf_counter() - started
        self.totals['step_seconds'] += elapsed
        self.totals['step_cpu_seconds'] += time.thread_time() - started_cpu
        self._frame_cost = elapsed if self._frame_cost == 0.0 else (
            0.9 * self._frame_cost + 0.1 * elapsed)
        if problem:
            self.simulation.restore(snapshot)  # the last good state, never the bad one
            self._on_instability(problem)
            return False
        self._last_good_state = state
        started = time.perf_counter()
        self._publish_frame(state, previous_time=previous.time)
        elapsed = time.perf_counter() - started
        self.totals['frames'] += 1
        self.totals['publish_seconds'] += elapsed
        self._publish_cost = elapsed if self._publish_cost == 0.0 else (
            0.9 * self._publish_cost + 0.1 * elapsed)
        return True

    def _on_instability(self, problem: str) -> None:
        """Never publish a bad state: reset, pause or hold per ``on_instability``."""
        action = self.config['on_instability']
        # 'reset' can meet the same blow-up again every few frames: log it once per period
        self.instabilities = getattr(self, 'instabilities', 0) + 1
        self.get_logger().error(
            f'simulation unstable after t = {self._last_good_state.time:.3f} s: {problem} '
            f"(on_instability = '{action}', {self.instabilities} so far); that state was not "
            'published.', throttle_duration_sec=WARN_PERIOD)
        if action == 'reset':
            self._reset()
        elif action == 'pause':  # at the last good state; ~/set_paused false retries
            self.paused = True
        else:  # 'hold': stay at the last good state until ~/reset or a parameter change
            self._instability = problem

    # ---------------------------------------------------------------- publishing
    def _publish_frame(self, state, previous_time: Optional[float] = None,
                       force: bool = False) -> None:
        config = self.config
        now = state.time
        previous = now - self._period if previous_time is None else previous_time
        header_stamp = stamp(now)
        if self._clock_pub is not None:
            self._clock_pub.publish(ClockMsg(clock=header_stamp))
        rate = config['publish_rate']
        if force or rate == 0.0 or crossed(previous, now, rate):
            self._publish_state(state, header_stamp)
        rate = config['wave_height_rate']
        if rate > 0.0 and (force or crossed(previous, now, rate)):
            self._publish_wave_height(now, header_stamp)
        rate = config['hull_rate']
        if rate > 0.0 and (force or crossed(previous, now, rate)):
            self._publish_hull(header_stamp)

    def _publish_state(self, state, header_stamp: Time) -> None:
        frame_id, child = self.config['frame_id'], self.config['child_frame_id']
        pose = PoseStamped()
        pose.header.stamp = header_stamp
        pose.header.frame_id = frame_id
        _fill_pose(pose.pose, state.position, state.orientation)
        self._pose_pub.publish(pose)

        body_v, body_w = telemetry.body_twist(state.orientation, state.velocity,
                                              state.angular_velocity)
        twist = Twist()
        _fill_vector(twist.linear, body_v)
        _fill_vector(twist.angular, body_w)
        self._twist_pub.publish(twist)

        odom = Odometry()
        odom.header = pose.header
        odom.child_frame_id = child
        odom.pose.pose = pose.pose
        odom.pose.covariance = telemetry.ODOM_POSE_COVARIANCE
        odom.twist.twist = twist
        odom.twist.covariance = telemetry.ODOM_TWIST_COVARIANCE
        self._odom_pub.publish(odom)

        wrench = WrenchStamped()
        wrench.header = pose.header
        _fill_vector(wrench.wrench.force, state.force)
        _fill_vector(wrench.wrench.torque, state.torque)
        self._wrench_pub.publish(wrench)

        if self._tf_pub is not None:
            transform = TransformStamped()
            transform.header = pose.header
            transform.child_frame_id = child
            _fill_vector(transform.transform.translation, state.position)
            _fill_quaternion(transform.transform.rotation, state.orientation)
            self._tf_pub.publish(TFMessage(transforms=[transform]))

    def _publish_wave_info(self) -> None:
        ocean = self.simulation.ocean
        geometry = telemetry.grid_geometry(ocean.grid_size, ocean.patch_size, ocean.sea_level)
        info = MapMetaData(resolution=geometry.resolution, width=geometry.width,
                           height=geometry.height)
        info.map_load_time = stamp(self.simulation.state.time)
        _fill_vector(info.origin.position, geometry.origin)
        info.origin.orientation.w = 1.0
        self._wave_info_pub.publish(info)

    def _publish_wave_height(self, now: float, header_stamp: Time) -> None:
        image = telemetry.grid_image(self.simulation.wave_height_grid(now))
        msg = Image(height=image.height, width=image.width, encoding=image.encoding,
                    is_bigendian=image.is_bigendian, step=image.step)
        msg.header.stamp = header_stamp
        msg.header.frame_id = self.config['frame_id']
        msg.data = image.data  # bytes: no per-element Python list
        self._wave_pub.publish(msg)

    def _publish_hull(self, header_stamp: Time) -> None:
        """The render mesh as a TRIANGLE_LIST in the body frame, placed by ``marker.pose``.

        The points (model frame relative to the centre of mass) never change, so the message
        is built once and only its stamp and pose are updated: the world vertices are
        ``pose * points`` = :meth:`Simulation.render_vertices` (thesis 2.6).
        """
        marker = self._hull_marker
        if marker is None:
            hull = self.simulation.hull
            body = telemetry.hull_triangles(
                hull.render_vertices - hull.center_of_mass, hull.render_faces)
            marker = Marker(ns=self.get_name(), id=0, type=Marker.TRIANGLE_LIST,
                            action=Marker.ADD)
            marker.scale.x = marker.scale.y = marker.scale.z = 1.0
            marker.color.r, marker.color.g, marker.color.b, marker.color.a = 0.8, 0.8, 0.8, 1.0
            marker.points = [Point(x=x, y=y, z=z) for x, y, z in body.tolist()]
            self._hull_marker = marker
        state = self.simulation.state
        marker.header.stamp = header_stamp
        marker.header.frame_id = self.config['frame_id']
        _fill_pose(marker.pose, state.position, state.orientation)
        self._hull_pub.publish(marker)

    def _report_status(self, wall: float) -> None:
        state = self.simulation.state
        elapsed = wall - self._status_wall
        self._achieved_rtf = (state.time - self._status_sim) / elapsed if elapsed > 0 else 0.0
        self._status_wall, self._status_sim = wall, state.time
        draft = self.draft()
        target = self._pacer.real_time_factor
        slow = (not self.paused and self._instability is None and target > 0.0
                and self._achieved_rtf < 0.9 * target)
        mode = 'paused' if self.paused else ('unstable' if self._instability else 'running')
        self.get_logger().info(
            f't = {state.time:.2f} s  rtf = {self._achieved_rtf:.2f}  position = '
            f'{_fmt_vector(state.position)} m  draft = {draft:.3f} m'
            + ('' if mode == 'running' else f'  [{mode}]'))
        status = DiagnosticStatus(
            level=DiagnosticStatus.ERROR if self._instability else (
                DiagnosticStatus.WARN if slow else DiagnosticStatus.OK),
            name=f'{self.get_fully_qualified_name()}: simulation',
            hardware_id=self.get_fully_qualified_name(),
            message=self._instability or (
                'cannot keep pace' if slow else mode))
        values = {
            'sim_time': f'{state.time:.6f}', 'frame': str(state.frame),
            'real_time_factor': f'{self._achieved_rtf:.4f}',
            'real_time_factor_target': f'{target:g}', 'paused': str(self.paused).lower(),
            'frame_cost_ms': f'{1e3 * self._frame_cost:.3f}',
            'publish_cost_ms': f'{1e3 * self._publish_cost:.3f}',
            'lag_events': str(self.lag_events), 'rejected_targets': str(self.rejected_targets),
            'rejected_parameters': str(self.rejected_parameters),
            'draft': f'{draft:.4f}', 'position': _fmt_vector(state.position)}
        status.values = [KeyValue(key=key, value=value) for key, value in values.items()]
        array = DiagnosticArray(status=[status])
        array.header.stamp = stamp(state.time)
        self._diagnostics_pub.publish(array)

    def draft(self) -> float:
        """Keel depth of the simulation mesh below the mean sea level (m)."""
        state, hull = self.simulation.state, self.simulation.hull
        vertices = telemetry.world_points(hull.vertices, hull.center_of_mass, state.position,
                                          state.orientation)
        return telemetry.draft(vertices, self.simulation.ocean.sea_level)

    # ---------------------------------------------------------------- services
    def _reset(self) -> None:
        self.simulation.reset()
        self._instability = None
        self._pending_target = None
        self._topic_target_wall = None
        self._last_good_state = self.simulation.state
        self._status_sim = self.simulation.state.time
        self._pacer.restart(self._now(), self.simulation.state.frame)
        self._publish_frame(self.simulation.state, force=True)

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response
                  ) -> Trigger.Response:
        self._reset()
        state = self.simulation.state
        response.success = True
        response.message = (f'reset to t = {state.time:g} s at {_fmt_vector(state.position)} m '
                            '(ship, controller, topic targets and ocean time).')
        return response

    def _on_set_paused(self, request: SetBool.Request, response: SetBool.Response
                       ) -> SetBool.Response:
        if not request.data and self._instability is not None:
            response.success = False
            response.message = (f'cannot resume an unstable simulation ({self._instability}); '
                                'call ~/reset or change a parameter first.')
            return response
        self.paused = bool(request.data)
        self._pacer.restart(self._now(), self.simulation.state.frame)
        response.success = True
        response.message = 'paused.' if self.paused else 'running.'
        return response

    def _on_step(self, request: Trigger.Request, response: Trigger.Response
                 ) -> Trigger.Response:
        if not self.paused or self._instability is not None:
            response.success = False
            response.message = ('~/step advances one frame only while paused; call '
                                '~/set_paused first.' if self._instability is None else
                                f'cannot step an unstable simulation ({self._instability}).')
            return response
        self._apply_targets(self._now())
        response.success = self._step_one()
        state = self.simulation.state
        response.message = f'frame {state.frame}, t = {state.time:g} s.'
        return response

    def _on_find_equilibrium(self, request: Trigger.Request, response: Trigger.Response
                             ) -> Trigger.Response:
        try:
            report = self.simulation.find_equilibrium()
        except ShipSimError as error:
            response.success = False
            response.message = str(error)
            return response
        self._instability = None
        self._pacer.restart(self._now(), self.simulation.state.frame)
        self._publish_frame(self.simulation.state, force=True)
        state = self.simulation.state
        response.success = True
        draft = _report_value(report, 'draft')
        draft = self.draft() if draft is None else float(draft)
        response.message = (f'draft {draft:.4f} m; centre of mass at '
                            f'{_fmt_vector(state.position)} m.')
        return response


def _report_value(report: Any, key: str) -> Optional[Any]:
    if isinstance(report, dict):
        return report.get(key)
    return getattr(report, key, None)


def _unusable(state) -> Optional[str]:
    """A sentence when a state must not be published, else None.

    ``Simulation.step`` already refuses absurd states (``ship_sim.dynamics.guard``, Froude-scaled
    limits) with InstabilityError; this is the node's last check before publishing.
    """
    for name in ('position', 'orientation', 'velocity', 'angular_velocity', 'force', 'torque'):
        if not np.all(np.isfinite(getattr(state, name))):
            return f"the {name.replace('_', ' ')} became non-finite"
    return None


def _fill_vector(target: Any, values: Sequence[float]) -> None:
    target.x, target.y, target.z = float(values[0]), float(values[1]), float(values[2])


def _fill_quaternion(target: Any, values: Sequence[float]) -> None:
    target.x, target.y = float(values[0]), float(values[1])
    target.z, target.w = float(values[2]), float(values[3])


def _fill_pose(pose: Any, position: Sequence[float], orientation: Sequence[float]) -> None:
    _fill_vector(pose.position, position)
    _fill_quaternion(pose.orientation, orientation)


def _fmt_vector(values: Sequence[float]) -> str:
    return '(' + ', '.join(f'{float(v):.2f}' for v in values) + ')'


def main(args: Optional[list[str]] = None) -> int:
    """Console script ``ship_sim_node``: spin one node until Ctrl-C or external shutdown."""
    try:
        rclpy.init(args=args)
    except RuntimeError as error:  # rcl's RCLError: a malformed params file or --ros-args rule
        reason = str(error).replace('failed to initialize rcl: ', '').split(', at /')[0]
        print(f"ship_sim_node: error: the ROS arguments were refused ({reason.rstrip('.')}).",
              file=sys.stderr)
        return 2
    node = None
    try:
        node = ShipSimNode()
        rclpy.spin(node)
    except ShipSimError as error:
        print(f'ship_sim_node: error: {error}', file=sys.stderr)
        return 2
    except MemoryError:
        print('ship_sim_node: error: out of memory; lower ocean.grid_size (or the mesh size) '
              'and try again.', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass
    finally:
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
