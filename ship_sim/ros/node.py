"""The ROS 2 node (imports rclpy): a thin adapter over a ``Simulation``.

The simulation is :class:`ship_sim.dynamics.simulation.Simulation`.  Parameters in (every
entry of ``ship_sim.config.PARAMETERS``, :mod:`ship_sim.ros.parameters`),
messages out (the topics of :mod:`ship_sim.ros.topics`, filled by
:mod:`ship_sim.ros.publishing`), targets in (:mod:`ship_sim.ros.targets`).  A steady-clock
timer at ``solver.frame_rate`` does all the work: it applies the latest validated target,
advances as many frames as wall time x ``real_time_factor`` asks for (each frame one compiled
call; :mod:`ship_sim.ros.pacing`, :mod:`ship_sim.ros.stepping`) and publishes.  Subscriptions
only store the latest validated target.  This module wires those parts to rclpy: publishers,
subscriptions, services, the timer, and the policy for unstable frames.

Run it with ``ship_sim_node [--ros-args --params-file F -p name:=value]`` (or
``python -m ship_sim.ros.node``); compose it by constructing :class:`ShipSimNode` objects
(``context``, ``namespace``, ``parameter_overrides``, ``cli_args``) and adding them to one
executor.
"""
from __future__ import annotations

import os
import sys

from ship_sim.ros.stopping import POLL_PERIOD, STOP_SIGNALS

# Started as the program (``python -m``, the ``ship_sim_node`` console script, ``ros2 run``):
# a stop during the imports below (seconds) is honoured as well.
if __name__ == '__main__' or os.path.basename(getattr(sys, 'argv', [''])[0]) == 'ship_sim_node':
    STOP_SIGNALS.install()

import time  # noqa: E402, I100
from typing import Any, Callable, Optional, Sequence  # noqa: E402

from geometry_msgs.msg import PoseStamped, Twist, TwistStamped
from rcl_interfaces.msg import SetParametersResult
import rclpy
from rclpy.clock import Clock, ClockType
from rclpy.executors import ExternalShutdownException, SingleThreadedExecutor
from rclpy.node import Node
from rclpy.parameter import Parameter
from rclpy.signals import SignalHandlerOptions
from rosgraph_msgs.msg import Clock as ClockMessage
from std_srvs.srv import SetBool, Trigger

from ship_sim.config import Config
from ship_sim.dynamics.simulation import Simulation
from ship_sim.errors import InstabilityError, ShipSimError
from ship_sim.ros import arguments, telemetry
from ship_sim.ros.commands import VesselTopics
from ship_sim.ros.interfaces import message_class, qos_profile
from ship_sim.ros.pacing import ClockFollower, Pacer
from ship_sim.ros.parameters import ParameterBridge, WARN_PERIOD
from ship_sim.ros.publishing import Publishing, stamp
from ship_sim.ros.status import (format_vector, RateMeter, Statistics, status_report,
                                 StatusReport)
from ship_sim.ros.stepping import Stepper
from ship_sim.ros.targets import hold_station_target, TargetArbiter
from ship_sim.ros.topics import CLOCK_IN, NODE_NAME, SUBSCRIBED_BY_NAME


class ShipSimNode(Node):
    """The ship simulation as a composable rclpy node (default name ``ship_sim``).

    Besides the ROS interfaces it exposes, for tests and benchmarks: ``config`` (the current
    :class:`~ship_sim.config.Config`), ``simulation``, ``paused``, ``instability`` (the
    sentence of a held unstable frame, or None), ``statistics`` (counters and costs,
    :class:`~ship_sim.ros.status.Statistics`) and ``publishing``.
    """

    PROGRAM = 'ship_sim_node'   # the console script, in error sentences
    finished = False            # True: nothing left to do, main() returns (lifecycle shutdown)

    def __init__(self, node_name: str = NODE_NAME, *,
                 simulation_factory: Optional[Callable[[Config], Any]] = None,
                 global_arguments: Optional[Sequence[str]] = None,
                 **node_kwargs: Any) -> None:
        """Declare the parameters, build the Simulation, create topics, services and timer.

        ``node_kwargs`` go to :class:`rclpy.node.Node` (``context``, ``namespace``,
        ``parameter_overrides``, ``cli_args``, ...).  ``global_arguments`` is the command
        line the context was initialised with (default ``sys.argv``, what ``rclpy.init``
        reads without ``args``); it only serves to name unknown parameters.  Raises
        :class:`~ship_sim.errors.ShipSimError` (one sentence) for a bad configuration.
        """
        started = time.perf_counter()
        super().__init__(node_name, **node_kwargs)
        try:
            self._build(simulation_factory, global_arguments, node_kwargs, started)
        except BaseException:  # a bad configuration, or a stop signal during start-up
            self.destroy_node()
            raise

    def _build(self, simulation_factory: Optional[Callable[[Config], Any]],
               global_arguments: Optional[Sequence[str]], node_kwargs: dict,
               started: float) -> None:
        """Everything but the rclpy node itself; the timer starts last, after the warm-up.

        The three phases are those of the lifecycle node (``ship_sim/ros/lifecycle.py``):
        construction, configure, activate.
        """
        self._declare(global_arguments, node_kwargs)
        self._configure(simulation_factory, started)
        self._activate()

    def _declare(self, global_arguments: Optional[Sequence[str]], node_kwargs: dict) -> None:
        """Every parameter of the table, declared, and the callbacks that validate later sets."""
        self._allow_undeclared = bool(node_kwargs.get('allow_undeclared_parameters'))
        self.statistics = Statistics()
        self.parameter_bridge = ParameterBridge(self, self.statistics)
        self.parameter_bridge.declare(self._override_names(global_arguments, node_kwargs))
        self.parameter_bridge.connect(self._apply_parameters)

    def _configure(self, simulation_factory: Optional[Callable[[Config], Any]],
                   started: float) -> None:
        """The simulation (ocean, hull, the kernel warmed up), publishers, subscriptions and
        services; no timer yet."""
        self.simulation = (simulation_factory or Simulation)(self.config)
        if getattr(self.simulation, 'hydrodynamics_note', ''):   # linear -> thesis, and why
            self.get_logger().info(self.simulation.hydrodynamics_note)
        self._steady = Clock(clock_type=ClockType.STEADY_TIME)
        self.paused = False
        self.instability: Optional[str] = None
        self.targets = TargetArbiter()
        self._stopped_on_timeout = False  # pid.on_timeout 'stop' switched the PID off
        self._status = RateMeter(self._now(), self.simulation.state.time)
        self._diagnostics = RateMeter(self._now(), self.simulation.state.time)

        self.publishing = Publishing(self, self.simulation, self.config)
        subscriptions = (('target_pose', self._on_target_pose),
                         ('target_velocity', self._on_target_velocity),
                         ('target_velocity_stamped', self._on_target_velocity_stamped))
        for name, callback in subscriptions:
            topic = SUBSCRIBED_BY_NAME[name]
            self.create_subscription(message_class(topic.type), name, callback,
                                     qos_profile(topic.qos))
        # cmd_vel, thruster/azimuth/rudder commands, actuators/state: control.mode actuators
        self.vessel_topics = (VesselTopics(self, self.simulation, self.config,
                                           self._warn_command)
                              if getattr(self.simulation, 'vessel', None) is not None else None)
        self.create_service(Trigger, '~/reset', self._on_reset)
        self.create_service(SetBool, '~/set_paused', self._on_set_paused)
        self.create_service(Trigger, '~/step', self._on_step)
        self.create_service(Trigger, '~/find_equilibrium', self._on_find_equilibrium)

        frame_rate = self.config['solver.frame_rate']
        period = 1.0 / frame_rate
        # use_sim_time with publish_clock false: follow an external /clock (read at start-up)
        if self.get_parameter('use_sim_time').value and not self.config['publish_clock']:
            self._pacer = ClockFollower(frame_rate)
            self.create_subscription(ClockMessage, '/clock', self._on_clock,
                                     qos_profile(CLOCK_IN))
            pace = 'following the external /clock'
        else:
            self._pacer = Pacer(frame_rate, self.config['real_time_factor'])
            pace = f"real-time factor {self.config['real_time_factor']:g}"
        self.publishing.time_base = self._pacer      # where the stamps lie
        warm_up = self._warm_up()
        self.stepper = Stepper(self.simulation, self.statistics, self._publish_stepped,
                               self._now, period)
        self.publishing.wave_info()
        state = self.simulation.state
        self.get_logger().info(
            f"simulating {self.config['ship.mesh']} on the {self.config['ocean.spectrum']} sea "
            f"at {frame_rate:g} fps x {self.config['solver.substeps']} substeps, {pace}; start "
            f'{format_vector(state.position)} m.')
        self.get_logger().info(
            f'started in {time.perf_counter() - started:.1f} s (of which {warm_up:.1f} s for '
            'the first frame: the kernel compiled or loaded from its cache).')

    def _activate(self) -> None:
        """Pacing from the current frame, that frame published, the stepping timer started.

        Following an external /clock, the frame waits for the first reading (its stamp).
        """
        self._restart_pacing()
        if not self._pacer.follows_clock or self._pacer.clock_ns is not None:
            self.publishing.frame(self.simulation.state, self.config, force=True)
        self._timer = self.create_timer(self.stepper.period, self._on_timer,
                                        clock=self._steady)

    def _warm_up(self) -> float:
        """Step one frame and undo it, so the kernel's compile (or cache load) is paid now.

        Seconds it took.  The simulation is restored to its snapshot (bit for bit the state
        it had); neither the statistics nor the pacing see this frame.
        """
        simulation = self.simulation
        started = time.perf_counter()
        snapshot = simulation.snapshot()
        try:
            simulation.step(1)
        except InstabilityError:
            pass  # the timer's first frame meets it again and handles it
        finally:
            simulation.restore(snapshot)
        return time.perf_counter() - started

    @property
    def config(self) -> Config:
        """The values the simulation runs with (changed by accepted parameter sets)."""
        return self.parameter_bridge.config

    def destroy_node(self) -> None:
        """rclpy's ``destroy_node``, after closing the Rerun recording (``rerun_path``)."""
        publishing = getattr(self, 'publishing', None)
        if publishing is not None:
            publishing.close()
        super().destroy_node()

    # ---------------------------------------------------------------- parameters
    def _override_names(self, global_arguments: Optional[Sequence[str]],
                        node_kwargs: dict) -> set[str]:
        """Names set by ``parameter_overrides``, ``cli_args`` and the global arguments."""
        names = {p.name for p in node_kwargs.get('parameter_overrides') or ()}
        command_line = list(node_kwargs.get('cli_args') or ())
        if node_kwargs.get('use_global_arguments', True):
            command_line += list(sys.argv if global_arguments is None else global_arguments)
        return names | arguments.parameter_names(command_line,
                                                 self.get_fully_qualified_name())

    def set_parameters(self, parameter_list: list[Parameter]) -> list[SetParametersResult]:
        """rclpy's ``set_parameters``; each refusal is counted and warned about (throttled)."""
        with self.parameter_bridge.counting_unknown(parameter_list, self._allow_undeclared):
            results = super().set_parameters(parameter_list)
        for result in results:
            self.parameter_bridge.count(result)
        return results

    def set_parameters_atomically(self, parameter_list: list[Parameter]
                                  ) -> SetParametersResult:
        """rclpy's ``set_parameters_atomically`` (the parameter services call it); counted."""
        with self.parameter_bridge.counting_unknown(parameter_list, self._allow_undeclared):
            result = super().set_parameters_atomically(parameter_list)
        return self.parameter_bridge.count(result)

    def _apply_parameters(self, new_config: Config, changed: set[str]) -> None:
        self.simulation.apply_config(new_config)
        if 'real_time_factor' in changed and not self._pacer.follows_clock:
            self._pacer.real_time_factor = new_config['real_time_factor']
            self._pacer.restart(self._now(), self.simulation.state.frame)
        if 'pid.enabled' in changed:
            self._stopped_on_timeout = False  # whoever set it last decides
        if self.targets.replaced_by(changed):
            self._clear_topic_targets()  # the newer parameter target wins over a topic one
        self.instability = None  # a held, unstable run may continue with the new values

    # ---------------------------------------------------------------- targets
    def _on_target_pose(self, msg: PoseStamped) -> None:
        p, q = msg.pose.position, msg.pose.orientation
        self._offer(self.targets.offer_pose, (p.x, p.y, p.z), (q.x, q.y, q.z, q.w),
                    msg.header.frame_id)

    def _on_target_velocity(self, msg: Twist) -> None:
        self._offer_velocity(msg, None)

    def _on_target_velocity_stamped(self, msg: TwistStamped) -> None:
        self._offer_velocity(msg.twist, msg.header.frame_id)

    def _offer_velocity(self, twist: Twist, frame_id: Optional[str]) -> None:
        v, w = twist.linear, twist.angular
        self._offer(self.targets.offer_velocity, (v.x, v.y, v.z), (w.x, w.y, w.z), frame_id)

    def _offer(self, offer: Callable[..., None], *fields: Any) -> None:
        try:
            offer(*fields, self.config['frame_id'], self.simulation.state.time)
        except ShipSimError as error:
            self.statistics.rejected_targets += 1
            self.get_logger().warning(
                f'{error} (ignored; {self.statistics.rejected_targets} rejected targets so far)',
                throttle_duration_sec=WARN_PERIOD)
            return
        if self._stopped_on_timeout:  # pid.on_timeout 'stop' switched it off: a new target
            self._stopped_on_timeout = False  # switches it back on
            self.set_parameters([Parameter('pid.enabled', value=True)])
        if not self.config['pid.enabled'] and self.vessel_topics is None:
            self.get_logger().warning('target received but pid.enabled is false: it has no '
                                      'effect until the PID is enabled.',
                                      throttle_duration_sec=WARN_PERIOD)

    def _apply_targets(self) -> None:
        """Apply the latest topic target; ``pid.target_timeout`` s of sim time without one:
        hold station where the ship is, or stop (``pid.on_timeout``), never the old targets."""
        state = self.simulation.state
        # the vessel holds a heading with its own station gains when pid.heading is off
        heading = self.config['pid.heading.enabled'] or self.vessel_topics is not None
        target = self.targets.take(heading, state, self.vessel_topics is not None)
        if target is not None:
            if target.pop('clear', False):
                self.simulation.clear_targets()
            self.simulation.set_target(**target)
            if self.vessel_topics is not None:  # a new target replaces a cmd_vel
                self.vessel_topics.board.received.pop('cmd_vel', None)
                self.simulation.vessel.clear_velocity_target()
        if self.vessel_topics is not None:
            line = self.vessel_topics.expire(self.config['command_timeout'],
                                             self.config['pid.on_timeout'])
            if line:
                self.get_logger().warning(line, throttle_duration_sec=WARN_PERIOD)
        timeout = self.config['pid.target_timeout']
        if self.targets.expired(state.time, timeout):
            self.targets.clear()
            action = self.config['pid.on_timeout']
            self._on_timeout(action)
            self.get_logger().warning(
                f'topic target not refreshed within pid.target_timeout = {timeout:g} s of sim '
                f"time (pid.on_timeout = '{action}'): "
                + ('holding station where the ship is.' if action == 'hold' else
                   'PID off until the next target.'), throttle_duration_sec=WARN_PERIOD)

    def _on_timeout(self, action: str) -> None:
        """``'hold'``: position/heading targets := the pose now, at rest; ``'stop'``: PID off
        (actuators: every actuator to zero until the next target or command)."""
        vessel = getattr(self.simulation, 'vessel', None)
        if vessel is not None:
            vessel.hold_station(self.simulation) if action == 'hold' else vessel.stop()
        elif action == 'hold':
            self.simulation.set_target(**hold_station_target(
                self.simulation.state, self.config['pid.heading.enabled']))
        elif self.config['pid.enabled']:
            self.set_parameters([Parameter('pid.enabled', value=False)])
            self._stopped_on_timeout = True

    def _warn_command(self, line: str) -> None:
        self.get_logger().warning(line, throttle_duration_sec=WARN_PERIOD)

    def _clear_topic_targets(self) -> None:
        """Back to the parameter targets (fixed or keyframed), keeping the motion."""
        self.targets.clear()
        self.simulation.clear_targets()

    # ---------------------------------------------------------------- stepping
    def _now(self) -> float:
        return self._steady.now().nanoseconds * 1e-9

    def _on_timer(self) -> None:
        wall = self._now()
        if not self.paused and self.instability is None:
            self._apply_targets()
            tick = self.stepper.advance(self._pacer, wall)
            if tick.problem:
                self._on_instability(tick.problem)
            elif tick.lag is not None:
                self.get_logger().warning(self._pacer.lag_sentence(
                    self.statistics.frame_cost, self.stepper.period, tick.lag),
                    throttle_duration_sec=WARN_PERIOD)
        if self._status.due(wall, self.config['status_period']):
            self.get_logger().info(self._status_report(self._status, wall).line)
        if self._diagnostics.due(wall, self.config['diagnostics_period']):
            report = self._status_report(self._diagnostics, wall)
            self.publishing.diagnostics(report, self.simulation.state.time)
            if self.vessel_topics is not None:
                self.vessel_topics.publish_diagnostics(stamp(self.simulation.state.time))

    def _on_clock(self, msg: ClockMessage) -> None:
        """A reading of the external /clock: anchor, hold or resume (ClockFollower)."""
        event = self._pacer.observe(msg.clock.sec * 1_000_000_000 + msg.clock.nanosec,
                                    self.simulation.state.frame)
        if event is None:
            return
        # one call site per severity and throttle (rclpy's logger wants it)
        if event.publish:              # the first reading (once): the frame has its stamp
            self.get_logger().info(event.sentence)
            self.publishing.frame(self.simulation.state, self.config, force=True)
        elif event.level == 'warning':
            self.get_logger().warning(event.sentence, throttle_duration_sec=WARN_PERIOD)
        else:
            self.get_logger().info(event.sentence, throttle_duration_sec=WARN_PERIOD)

    def _publish_stepped(self, state: Any, previous_time: float) -> None:
        self.publishing.frame(state, self.config, previous_time=previous_time)
        if self.vessel_topics is not None:
            self.vessel_topics.publish_state(stamp(state.time))

    def _step_one(self) -> bool:
        """Advance one frame and publish; False when the state became unusable."""
        problem = self.stepper.step()
        if problem:
            self._on_instability(problem)
        return not problem

    def _on_instability(self, problem: str) -> None:
        """Never publish a bad state: reset, pause or hold per ``on_instability``."""
        action = self.config['on_instability']
        self.statistics.instabilities += 1
        # 'reset' can meet the same blow-up again every few frames: log it once per period
        self.get_logger().error(
            f'simulation unstable after t = {self.stepper.last_good.time:.3f} s: {problem} '
            f"(on_instability = '{action}', {self.statistics.instabilities} so far); that "
            'state was not published.', throttle_duration_sec=WARN_PERIOD)
        if action == 'reset':
            self._reset()
        elif action == 'pause':  # at the last good state; ~/set_paused false retries
            self.paused = True
        else:  # 'hold': stay at the last good state until ~/reset or a parameter change
            self.instability = problem

    # ---------------------------------------------------------------- status
    def _status_report(self, meter: RateMeter, wall: float) -> StatusReport:
        """The report now; ``meter`` measures the real-time factor since its last report."""
        state = self.simulation.state
        return status_report(state, self.draft(), meter.measure(wall, state.time),
                             self._pacer.real_time_factor, self.paused, self.instability,
                             self.statistics)

    def draft(self) -> float:
        """Keel depth of the simulation mesh below the mean sea level (m)."""
        state, hull = self.simulation.state, self.simulation.hull
        vertices = telemetry.world_points(hull.vertices, hull.center_of_mass, state.position,
                                          state.orientation)
        return telemetry.draft(vertices, self.simulation.ocean.sea_level)

    # ---------------------------------------------------------------- services
    def _restart_pacing(self) -> None:
        self._pacer.restart(self._now(), self.simulation.state.frame)

    def _reset(self) -> None:
        self.simulation.reset()
        self.instability = None
        self.targets.clear()
        if self.vessel_topics is not None:
            self.vessel_topics.board.clear()
        self.stepper.last_good = self.simulation.state
        self._status.sim_time = self._diagnostics.sim_time = self.simulation.state.time
        self._pacer.restart(self._now(), self.simulation.state.frame, rewind=True)
        self.publishing.frame(self.simulation.state, self.config, force=True)

    def _on_reset(self, request: Trigger.Request, response: Trigger.Response
                  ) -> Trigger.Response:
        self._reset()
        state = self.simulation.state
        response.success = True
        response.message = (f'reset to t = {state.time:g} s at {format_vector(state.position)} '
                            'm (ship, controller, topic targets and ocean time).')
        return response

    def _on_set_paused(self, request: SetBool.Request, response: SetBool.Response
                       ) -> SetBool.Response:
        if not request.data and self.instability is not None:
            response.success = False
            response.message = (f'cannot resume an unstable simulation ({self.instability}); '
                                'call ~/reset or change a parameter first.')
            return response
        self.paused = bool(request.data)
        self._restart_pacing()
        response.success = True
        response.message = 'paused.' if self.paused else 'running.'
        return response

    def _on_step(self, request: Trigger.Request, response: Trigger.Response
                 ) -> Trigger.Response:
        if not self.paused or self.instability is not None:
            response.success = False
            response.message = ('~/step advances one frame only while paused; call '
                                '~/set_paused first.' if self.instability is None else
                                f'cannot step an unstable simulation ({self.instability}).')
            return response
        refusal = self._pacer.step_refusal(self.simulation.state.frame)
        if refusal:   # following an external /clock: never a stamp ahead of it
            response.success = False
            response.message = refusal
            return response
        self._apply_targets()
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
        self.instability = None
        self._restart_pacing()
        self.publishing.frame(self.simulation.state, self.config, force=True)
        state = self.simulation.state
        response.success = True
        draft = _report_value(report, 'draft')
        draft = self.draft() if draft is None else float(draft)
        response.message = (f'draft {draft:.4f} m; centre of mass at '
                            f'{format_vector(state.position)} m.')
        return response


def _report_value(report: Any, key: str) -> Optional[Any]:
    """A field of an equilibrium report (a dataclass, or a dict from a custom simulation)."""
    if isinstance(report, dict):
        return report.get(key)
    return getattr(report, key, None)


def main(args: Optional[list[str]] = None, node_class: Optional[type] = None) -> int:
    """Console script ``ship_sim_node``: spin one node until SIGINT, SIGTERM or external shutdown.

    ``node_class`` (default :class:`ShipSimNode`) is the node to run; the loop also ends when
    the node says it is ``finished`` (a lifecycle node after its shutdown transition).

    rclpy's own signal handlers are off: :data:`~ship_sim.ros.stopping.STOP_SIGNALS` turns a
    stop at any moment (start-up, running, paused, a service call) into an orderly end --
    the spin loop returns, the node is destroyed, the context shut down -- and exit status 0.
    """
    node_class = node_class or ShipSimNode
    program = node_class.PROGRAM
    STOP_SIGNALS.install()
    try:
        rclpy.init(args=args, signal_handler_options=SignalHandlerOptions.NO)
    except RuntimeError as error:  # rcl's RCLError: a malformed params file or --ros-args rule
        reason = str(error).replace('failed to initialize rcl: ', '').split(', at /')[0]
        print(f"{program}: error: the ROS arguments were refused ({reason.rstrip('.')}).",
              file=sys.stderr)
        return 2
    node = None
    executor = None
    try:
        with STOP_SIGNALS.interruptible():  # building the ocean, hull and kernel takes seconds
            node = node_class(global_arguments=args)
        executor = SingleThreadedExecutor()
        executor.add_node(node)
        while rclpy.ok() and not STOP_SIGNALS.requested and not node.finished:
            executor.spin_once(timeout_sec=POLL_PERIOD)
    except ShipSimError as error:
        print(f'{program}: error: {error}', file=sys.stderr)
        return 2
    except MemoryError:
        print(f'{program}: error: out of memory; lower ocean.grid_size (or the mesh size) '
              'and try again.', file=sys.stderr)
        return 2
    except (KeyboardInterrupt, ExternalShutdownException):
        pass  # a stop signal during start-up, or the context was shut down from outside
    finally:
        if executor is not None:
            executor.shutdown(timeout_sec=1.0)
        if node is not None:
            node.destroy_node()
        rclpy.try_shutdown()
    return 0


if __name__ == '__main__':
    sys.exit(main())
