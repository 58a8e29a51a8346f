"""The validated parameter values: :class:`Config`.

A :class:`Config` is an immutable, validated mapping from every parameter name to its value.
Build one with :meth:`Config.load` (params files + ``KEY=VALUE`` overrides) or
``Config(values)``; change one with :meth:`Config.replace`, which validates the result as a
whole and returns a new object.  Any refusal raises :class:`~ship_sim.errors.ParameterError`
with one sentence naming the parameter and what was expected.
"""
from __future__ import annotations

from typing import Any, Iterable, Iterator, Mapping, Optional

import yaml

from ship_sim.config.checks import CHECKS
from ship_sim.config.params_file import parse_assignment, read_params_file
from ship_sim.config.table import DEFAULTS, PARAMETERS_BY_NAME
from ship_sim.errors import ParameterError


class Config(Mapping[str, Any]):
    """Immutable, validated values of every parameter (defaults filled in)."""

    __slots__ = ('_values',)

    def __init__(self, values: Optional[Mapping[str, Any]] = None) -> None:
        merged = dict(DEFAULTS)
        for name, value in (values or {}).items():
            parameter = PARAMETERS_BY_NAME.get(name)
            if parameter is None:
                raise ParameterError(_unknown(name))
            merged[name] = parameter.coerce(value)
        for check in CHECKS:
            sentence = check(merged)
            if sentence:
                raise ParameterError(sentence)
        object.__setattr__(self, '_values', merged)

    def __setattr__(self, name: str, value: Any) -> None:
        raise AttributeError('Config is immutable; use replace().')

    @classmethod
    def load(cls, params_files: Iterable[str] = (), assignments: Iterable[str] = (),
             overrides: Optional[Mapping[str, Any]] = None,
             node_fqn: str = '/ship_sim') -> 'Config':
        """Layer params files (in order), then ``KEY=VALUE`` assignments, then ``overrides``."""
        values: dict[str, Any] = {}
        for path in params_files:
            values.update(read_params_file(path, node_fqn))
        for text in assignments:
            key, value = parse_assignment(text)
            values[key] = value
        values.update(overrides or {})
        return cls(values)

    def replace(self, changes: Mapping[str, Any]) -> 'Config':
        """Return a new Config with ``changes`` applied (validated as a whole)."""
        values = dict(self._values)
        values.update(changes)
        return Config(values)

    def changed(self, other: 'Config') -> set[str]:
        """Names whose values differ between ``self`` and ``other``."""
        return {name for name in self._values if self._values[name] != other[name]}

    def section(self, prefix: str) -> dict[str, Any]:
        """Values under ``prefix.`` with the prefix removed (``section('ocean')['seed']``)."""
        start = prefix + '.'
        return {k[len(start):]: v for k, v in self._values.items() if k.startswith(start)}

    def to_params_yaml(self, node_key: str = '/**', only_changed: bool = False) -> str:
        """Render as a ROS 2 parameters file (nested), e.g. to store beside a run."""
        tree: dict[str, Any] = {}
        for name, value in self._values.items():
            if only_changed and value == DEFAULTS[name]:
                continue
            node = tree
            *parents, leaf = name.split('.')
            for part in parents:
                node = node.setdefault(part, {})
            node[leaf] = list(value) if isinstance(value, tuple) else value
        return yaml.safe_dump({node_key: {'ros__parameters': tree}}, sort_keys=False)

    def __getitem__(self, name: str) -> Any:
        try:
            return self._values[name]
        except KeyError:
            raise ParameterError(_unknown(name)) from None

    def __iter__(self) -> Iterator[str]:
        return iter(self._values)

    def __len__(self) -> int:
        return len(self._values)

    def __repr__(self) -> str:
        changed = {k: v for k, v in self._values.items() if v != DEFAULTS[k]}
        return f'Config({changed!r})'

    def __eq__(self, other: object) -> bool:
        return isinstance(other, Config) and self._values == other._values

    def __hash__(self) -> int:
        return hash(tuple(sorted(self._values.items())))


def _unknown(name: str) -> str:
    close = [n for n in PARAMETERS_BY_NAME if n.split('.')[-1] == name.split('.')[-1]]
    hint = f" (did you mean '{close[0]}'?)" if close else ''
    return f"unknown parameter '{name}'{hint}."
