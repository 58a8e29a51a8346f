"""The ship simulation as a managed (lifecycle) node: ``ship_sim_lifecycle_node``.

:class:`ShipSimLifecycleNode` is :class:`~ship_sim.ros.node.ShipSimNode` run through the
ROS 2 node lifecycle (``rclpy.lifecycle``, the managed-node design of
https://design.ros2.org/articles/node_lifecycle.html), so that a lifecycle manager (nav2's,
or any client of the ``~/change_state`` service) brings it up and down:

* constructed (``unconfigured``): the parameters are declared and can be set; nothing else;
* ``configure``: builds the ocean and the hull, warms the kernel up and creates the
  publishers (lifecycle publishers: silent until active), subscriptions and services;
* ``activate``: pacing restarts from the current frame, which is published, and the stepping
  timer starts; ``deactivate`` stops the timer (the ship pauses where it is, nothing is
  published) -- a later ``activate`` goes on from that frame;
* ``cleanup``: frees the simulation and every entity ``configure`` created;
* ``shutdown`` (from any state): frees everything and ends the program (exit status 0).

A transition the current state does not offer (``activate`` while unconfigured, say) is
refused -- ``success`` false -- with one sentence naming the state and the transitions it
offers, and the node goes on (rclpy alone would raise out of the service callback).  A
configuration that cannot be built (a missing mesh file) fails ``configure`` with one
sentence and the node stays unconfigured.
"""
from __future__ import annotations

import os
import sys

from ship_sim.ros.stopping import STOP_SIGNALS

# Started as the program: a stop during the imports below is honoured as well (ros/node.py).
if (__name__ == '__main__'
        or os.path.basename(getattr(sys, 'argv', [''])[0]) == 'ship_sim_lifecycle_node'):
    STOP_SIGNALS.install()

import time  # noqa: E402, I100
from typing import Any, Callable, Optional, Sequence  # noqa: E402

from lifecycle_msgs.srv import ChangeState
from rclpy.lifecycle import LifecycleNode, LifecycleState, TransitionCallbackReturn
from rclpy.lifecycle.publisher import LifecyclePublisher

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.ros.node import main as run_node, ShipSimNode

SUCCESS = TransitionCallbackReturn.SUCCESS
FAILURE = TransitionCallbackReturn.FAILURE


class ShipSimLifecycleNode(ShipSimNode, LifecycleNode):
    """:class:`~ship_sim.ros.node.ShipSimNode` as a managed node (starts ``unconfigured``).

    Constructed like the plain node (``context``, ``namespace``, ``parameter_overrides``,
    ``simulation_factory``, ...); ``simulation`` is None until configured.
    """

    PROGRAM = 'ship_sim_lifecycle_node'
    _managing = False     # True while configuring: publishers become lifecycle publishers

    def _build(self, simulation_factory: Optional[Callable[[Config], Any]],
               global_arguments: Optional[Sequence[str]], node_kwargs: dict,
               started: float) -> None:
        """Only the parameters; the rest waits for ``configure`` and ``activate``."""
        self._simulation_factory = simulation_factory
        self.simulation = None
        self._timer = None
        self._created: list[Any] = []   # what configure created, destroyed by cleanup
        self._declare(global_arguments, node_kwargs)
        self._checked_change_state = self._service_change_state.callback
        self._service_change_state.callback = self._on_change_state
        self.get_logger().info(
            f'unconfigured (parameters declared in {time.perf_counter() - started:.1f} s); '
            'configure builds the ocean and the hull, activate starts the simulation.')

    # ---------------------------------------------------------------- transitions
    def on_configure(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Build the ocean, hull and kernel, publishers, subscriptions, services."""
        before = self._entities()
        self._managing = True
        try:
            self._configure(self._simulation_factory, time.perf_counter())
        except (ShipSimError, MemoryError) as error:
            reason = ('out of memory; lower ocean.grid_size (or the mesh size)'
                      if isinstance(error, MemoryError) else str(error).rstrip('.'))
            self._created = [entity for entity in self._entities() if entity not in before]
            self._free()
            self.get_logger().error(f'configure failed: {reason}; the node stays '
                                    'unconfigured (change the parameters and configure again).')
            return FAILURE
        finally:
            self._managing = False
        self._created = [entity for entity in self._entities() if entity not in before]
        return super().on_configure(state)

    def on_activate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Publishers on, pacing from the current frame, that frame published, timer on."""
        result = super().on_activate(state)
        if result == SUCCESS:
            # latched messages sent while the publishers were off went nowhere: again now
            self.publishing.wave_info()
            if hasattr(self.publishing, '_static'):
                self.publishing._static = None   # /tf_static is re-sent with the next frame
            self._activate()
            self.get_logger().info(f'active from t = {self.simulation.state.time:g} s.')
        return result

    def on_deactivate(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Timer off (the ship pauses where it is), publishers off."""
        self._stop_timer()
        self.get_logger().info(f'inactive at t = {self.simulation.state.time:g} s.')
        return super().on_deactivate(state)

    def on_cleanup(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Free the simulation and everything configure created."""
        self._free()
        self.get_logger().info('unconfigured: simulation freed.')
        return super().on_cleanup(state)

    def on_shutdown(self, state: LifecycleState) -> TransitionCallbackReturn:
        """Free everything (from any state); the program ends (``finished``)."""
        self._stop_timer()
        self._free()
        self.finished = True
        self.get_logger().info(f'shut down from {state.label}.')
        return super().on_shutdown(state)

    def on_error(self, state: LifecycleState) -> TransitionCallbackReturn:
        """A transition raised: free everything and go back to unconfigured."""
        self._stop_timer()
        self._free()
        self.get_logger().error(f'a transition from {state.label} failed unexpectedly: '
                                'simulation freed, the node is unconfigured.')
        return super().on_error(state)

    def _on_change_state(self, request: ChangeState.Request, response: ChangeState.Response
                         ) -> ChangeState.Response:
        """``~/change_state``: a transition the current state does not offer is refused."""
        transition = request.transition
        machine = self._state_machine
        offered = machine.available_transitions   # (id, label, start id, start, goal id, goal)
        if any((t[1] == transition.label) if transition.label else (t[0] == transition.id)
               for t in offered):
            return self._checked_change_state(request, response)
        names = {t[0]: t[1] for t in machine.transition_graph}
        name = transition.label or names.get(transition.id, f'with id {transition.id}')
        current = machine.current_state[1]
        choices = ', '.join(sorted({t[1] for t in offered})) or 'none'
        self.get_logger().warning(
            f"lifecycle transition '{name}' refused: the node is {current}, which offers "
            f'{choices}; nothing changed.')
        response.success = False
        return response

    # ---------------------------------------------------------------- entities
    def create_publisher(self, *args: Any, **kwargs: Any) -> Any:
        """While configuring, a lifecycle publisher (publishes only while active)."""
        if self._managing:
            return self.create_lifecycle_publisher(*args, **kwargs)
        return super().create_publisher(*args, **kwargs)

    def _entities(self) -> list[Any]:
        return [*self.publishers, *self.subscriptions, *self.services, *self.timers,
                *self.clients]

    def _stop_timer(self) -> None:
        if self._timer is not None:
            self.destroy_timer(self._timer)
            self._timer = None

    def _free(self) -> None:
        """Destroy what configure created; drop the simulation (ocean, hull, kernel inputs)."""
        for entity in self._created:
            if isinstance(entity, LifecyclePublisher):
                self.destroy_lifecycle_publisher(entity)
            else:
                for destroy in (self.destroy_publisher, self.destroy_subscription,
                                self.destroy_service, self.destroy_timer, self.destroy_client):
                    if destroy(entity):
                        break
        self._created = []
        close = getattr(getattr(self, 'publishing', None), 'close', None)
        if close is not None:
            close()      # a Rerun recording (rerun_path) is finished
        self.simulation = self.publishing = self.stepper = self.vessel_topics = None

    def _apply_parameters(self, new_config: Config, changed: set[str]) -> None:
        """Unconfigured: nothing to apply yet (configure builds from the new values)."""
        if self.simulation is not None:
            super()._apply_parameters(new_config, changed)


def main(args: Optional[list[str]] = None) -> int:
    """Console script ``ship_sim_lifecycle_node``: the managed node until shutdown or a stop."""
    return run_node(args, ShipSimLifecycleNode)


if __name__ == '__main__':
    sys.exit(main())
