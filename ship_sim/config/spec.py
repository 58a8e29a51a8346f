"""The declaration of one parameter (:class:`ParameterSpec`) and the parameter kinds.

A :class:`ParameterSpec` names a parameter, its kind, default, unit and range, and turns a
raw value (from YAML, ``--set`` or a ROS 2 parameter) into the normalised one or refuses it
with one :class:`~ship_sim.errors.ParameterError` sentence.
"""
from __future__ import annotations

from dataclasses import dataclass
import math
from typing import Any, Optional

from ship_sim.errors import ParameterError

# Parameter kinds (mirroring ROS 2 parameter types).
DOUBLE = 'double'
INTEGER = 'integer'
BOOL = 'bool'
STRING = 'string'
DOUBLE_ARRAY = 'double_array'


@dataclass(frozen=True)
class ParameterSpec:
    """Declaration of one parameter.

    ``length`` fixes the size of a ``double_array`` (``None``: any length); with
    ``broadcast`` a scalar is accepted and repeated ``length`` times (per-axis gains).
    ``minimum``/``maximum`` bound a number or every array element; ``exclusive_minimum``
    makes the lower bound strict.  ``read_only`` parameters need a rebuild of the ocean or the
    hull; the node refuses to change them while running.
    """

    name: str
    kind: str
    default: Any
    description: str
    unit: str = ''
    minimum: Optional[float] = None
    maximum: Optional[float] = None
    exclusive_minimum: bool = False
    choices: tuple = ()
    length: Optional[int] = None
    broadcast: bool = False
    read_only: bool = False

    def describe_range(self) -> str:
        low = ''
        if self.minimum is not None:
            low = ('> ' if self.exclusive_minimum else '>= ') + _fmt(self.minimum)
        high = '' if self.maximum is None else '<= ' + _fmt(self.maximum)
        return ' and '.join(part for part in (low, high) if part)

    def coerce(self, value: Any) -> Any:
        """Return ``value`` normalised to this parameter's type, or raise ParameterError."""
        where = f"parameter '{self.name}'"
        if self.kind == DOUBLE:
            return self._number(value, where)
        if self.kind == INTEGER:
            if isinstance(value, bool) or not isinstance(value, int):
                if isinstance(value, float) and value.is_integer():
                    value = int(value)
                else:
                    raise ParameterError(f'{where} expects an integer, got {value!r}.')
            self._check_range(value, where)
            return int(value)
        if self.kind == BOOL:
            if not isinstance(value, bool):
                raise ParameterError(f'{where} expects true or false, got {value!r}.')
            return value
        if self.kind == STRING:
            if not isinstance(value, str):
                raise ParameterError(f'{where} expects a string, got {value!r}.')
            if self.choices and value not in self.choices:
                raise ParameterError(
                    f"{where} expects one of {', '.join(self.choices)}, got {value!r}.")
            return value
        if self.kind == DOUBLE_ARRAY:
            if self.broadcast and _is_number(value):
                value = [value] * (self.length or 1)
            if isinstance(value, (str, bytes)) or not isinstance(value, (list, tuple)):
                if hasattr(value, 'tolist'):
                    value = value.tolist()
                else:
                    shape = f'a list of {self.length} numbers' if self.length else 'a list'
                    raise ParameterError(f'{where} expects {shape}, got {value!r}.')
            if self.length is not None and len(value) != self.length:
                extra = ' (or one number for all axes)' if self.broadcast else ''
                raise ParameterError(
                    f'{where} expects {self.length} numbers{extra}, got {len(value)}.')
            return tuple(self._number(item, where) for item in value)
        raise AssertionError(f'unknown parameter kind {self.kind}')

    def _number(self, value: Any, where: str) -> float:
        if not _is_number(value):
            raise ParameterError(f'{where} expects a number, got {value!r}.')
        number = float(value)
        if not math.isfinite(number):
            raise ParameterError(f'{where} expects a finite number, got {value!r}.')
        self._check_range(number, where)
        return number

    def _check_range(self, number: float, where: str) -> None:
        too_low = self.minimum is not None and (
            number <= self.minimum if self.exclusive_minimum else number < self.minimum)
        too_high = self.maximum is not None and number > self.maximum
        if too_low or too_high:
            unit = f' {self.unit}' if self.unit else ''
            raise ParameterError(
                f'{where} expects a value {self.describe_range()}{unit}, got {_fmt(number)}.')


def _is_number(value: Any) -> bool:
    return isinstance(value, (int, float)) and not isinstance(value, bool)


def _fmt(number: float) -> str:
    return f'{number:g}'
