"""The parameter bridge: ``ship_sim.config.PARAMETERS`` as ROS 2 parameters (imports rclpy).

Every table entry is declared under its dotted name with a descriptor (type, description with
unit, range, choices, read-only).  Values come from the node's overrides (params files,
``-p`` rules, ``parameter_overrides``) and go through :class:`~ship_sim.config.Config`, so
the node runs with exactly what ``ship-sim run`` would read from the same files.  Live sets
are coerced before (YAML ``1000`` for a double), validated as a whole during (types, NaN,
ranges, consistency, read-only: refused with one sentence, nothing changes) and applied after
the set (:class:`ParameterBridge`).

Overrides of names that are not in the table are named in one warning.  rclpy keeps the
overrides private and its ``automatically_declare_parameters_from_overrides`` cannot declare an
empty list (``ochi_parameters: []`` reaches rcl untyped), so the names come from the node's
own arguments (:mod:`ship_sim.ros.arguments`) and ``parameter_overrides``.
"""
from __future__ import annotations

from contextlib import contextmanager
import sys
from typing import Any, Callable, Iterable, Iterator, Optional, Sequence

from rcl_interfaces.msg import (FloatingPointRange, IntegerRange, ParameterDescriptor,
                                ParameterValue, SetParametersResult)
from rclpy.exceptions import ParameterNotDeclaredException
from rclpy.node import Node
from rclpy.parameter import Parameter

from ship_sim.config import (BOOL, Config, DOUBLE, DOUBLE_ARRAY, INTEGER, PARAMETERS,
                             PARAMETERS_BY_NAME, ParameterSpec, STRING)
from ship_sim.errors import ParameterError, ShipSimError
from ship_sim.ros.status import Statistics

ROS_TYPES = {
    DOUBLE: Parameter.Type.DOUBLE,
    INTEGER: Parameter.Type.INTEGER,
    BOOL: Parameter.Type.BOOL,
    STRING: Parameter.Type.STRING,
    DOUBLE_ARRAY: Parameter.Type.DOUBLE_ARRAY,
}
# Parameters rclpy itself declares on every node.
RCLPY_PARAMETERS = ('use_sim_time', 'start_type_description_service')
WARN_PERIOD = 5.0  # s, throttle of repeated warnings


def ros_value(spec: ParameterSpec, value: Any) -> Any:
    """A coerced config value as the Python value rclpy stores (lists for arrays)."""
    return [float(v) for v in value] if spec.kind == DOUBLE_ARRAY else value


def plain_value(value: Any) -> Any:
    """An rclpy parameter value as Config takes it (arrays as lists)."""
    return list(value) if hasattr(value, 'tolist') or isinstance(value, tuple) else value


def canonical_parameter(parameter: Parameter) -> Parameter:
    """``parameter`` with its value coerced to the table's type (YAML ``1000`` -> ``1000.0``).

    Values the table refuses are returned unchanged, so the on-set callback reports them.
    """
    spec = PARAMETERS_BY_NAME.get(parameter.name)
    if spec is None or parameter.type_ == Parameter.Type.NOT_SET:
        return parameter
    try:
        value = spec.coerce(plain_value(parameter.value))
    except ParameterError:
        return parameter
    return Parameter(parameter.name, ROS_TYPES[spec.kind], ros_value(spec, value))


def parameter_descriptor(spec: ParameterSpec) -> ParameterDescriptor:
    """The final descriptor of a table entry: type, description with unit, range, read-only."""
    unit = f' [{spec.unit}]' if spec.unit else ''
    descriptor = ParameterDescriptor(
        name=spec.name, type=ROS_TYPES[spec.kind].value, description=spec.description + unit,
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


def parameter_value(spec: ParameterSpec, value: Any) -> ParameterValue:
    """A coerced config value as a ``rcl_interfaces/ParameterValue`` of the table's type."""
    return Parameter(spec.name, ROS_TYPES[spec.kind],
                     ros_value(spec, value)).get_parameter_value()


def parameter_overrides(config: Config, only_changed: bool = True) -> list[Parameter]:
    """``config`` as rclpy ``parameter_overrides`` (to build a node from a Config)."""
    return [Parameter(spec.name, ROS_TYPES[spec.kind], ros_value(spec, config[spec.name]))
            for spec in PARAMETERS
            if not only_changed or config[spec.name] != spec.coerce(spec.default)]


def unknown_names(names: Iterable[str]) -> list[str]:
    """The override names neither the table nor rclpy declares, sorted."""
    return sorted({name for name in names if name not in PARAMETERS_BY_NAME
                   and name not in RCLPY_PARAMETERS and not name.startswith('qos_overrides.')})


def _changes(parameters: Sequence[Parameter]) -> dict[str, Any]:
    return {p.name: plain_value(p.value) for p in parameters if p.name in PARAMETERS_BY_NAME}


class ParameterBridge:
    """Declares the table on ``node`` and keeps :attr:`config` in step with its parameters.

    ``apply(new_config, changed_names)`` is called after every accepted set that changes a
    value; it may raise :class:`~ship_sim.errors.ShipSimError` to keep the old values.
    Refused sets are counted in ``statistics.rejected_parameters``.
    """

    def __init__(self, node: Node, statistics: Statistics) -> None:
        self._node = node
        self._statistics = statistics
        self._apply: Optional[Callable[[Config, set[str]], None]] = None
        self.config: Optional[Config] = None

    def declare(self, override_names: Iterable[str]) -> Config:
        """Declare every table entry; values from the overrides, coerced by Config.

        Parameters are first declared with dynamic typing, so a YAML ``1000`` for a double or
        ``[0, 0, 1]`` for a double array is accepted deliberately; the values then go through
        :class:`Config` (one sentence on refusal) and each parameter gets its final, typed
        descriptor with the coerced value.
        """
        node = self._node
        values = {}
        for spec in PARAMETERS:
            declared = node.declare_parameter(
                spec.name, ros_value(spec, spec.coerce(spec.default)),
                ParameterDescriptor(dynamic_typing=True, description=spec.description))
            if declared.type_ != Parameter.Type.NOT_SET:
                values[spec.name] = plain_value(declared.value)
        # rclpy silently ignores overrides nobody declares: name the typos once.
        unknown = unknown_names(override_names)
        if unknown:
            node.get_logger().warning(
                'ignoring unknown parameters ' + ', '.join(f"'{name}'" for name in unknown)
                + ' (not in ship_sim.config.PARAMETERS).')
        config = Config(values)
        for spec in PARAMETERS:
            node.set_descriptor(spec.name, parameter_descriptor(spec),
                                parameter_value(spec, config[spec.name]))
        self.config = config
        return config

    def connect(self, apply: Callable[[Config, set[str]], None]) -> None:
        """Coerce, validate and apply every later set (the node's set callbacks)."""
        self._apply = apply
        self._node.add_pre_set_parameters_callback(self._pre_set)
        self._node.add_on_set_parameters_callback(self._validate)
        self._node.add_post_set_parameters_callback(self._post_set)

    @contextmanager
    def counting_unknown(self, parameters: Sequence[Parameter],
                         allow_undeclared: bool = False) -> Iterator[None]:
        """Count a set of an undeclared name (rclpy raises; the exception goes on).

        The exception names the undeclared parameters: rclpy's own check consumes its
        generator of names before listing them and says ``undeclared parameter(s): []``.
        """
        try:
            undeclared = [parameter.name for parameter in parameters
                          if not self._node.has_parameter(parameter.name)]
            if undeclared and not allow_undeclared:
                raise ParameterNotDeclaredException(undeclared)
            yield
        except ParameterNotDeclaredException as error:
            self.count(SetParametersResult(successful=False, reason=str(error)))
            raise

    def count(self, result: SetParametersResult) -> SetParametersResult:
        """Count and warn about (throttled) ``result`` if it is a refusal."""
        if not result.successful:
            self._statistics.rejected_parameters += 1
            self._node.get_logger().warning(
                f'parameter set refused: {result.reason} '
                f'({self._statistics.rejected_parameters} refused parameter sets so far)',
                throttle_duration_sec=WARN_PERIOD)
        return result

    def _pre_set(self, parameters: list[Parameter]) -> list[Parameter]:
        return [canonical_parameter(parameter) for parameter in parameters]

    def _validate(self, parameters: list[Parameter]) -> SetParametersResult:
        """Validate the whole change (types, NaN, ranges, consistency, read-only); no effects."""
        changes = _changes(parameters)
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

    def _post_set(self, parameters: list[Parameter]) -> None:
        changes = _changes(parameters)
        if not changes:
            return
        new_config = self.config.replace(changes)
        changed = self.config.changed(new_config)
        if not changed:
            return
        try:
            self._apply(new_config, changed)
        except ShipSimError as error:  # validated above; should not happen
            self._node.get_logger().error(f'parameter change not applied: {error}')
            return
        self.config = new_config
        self._node.get_logger().info('parameters set: ' + ', '.join(
            f'{name}={new_config[name]!r}' for name in sorted(changed)))
