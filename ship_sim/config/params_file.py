"""ROS 2 parameters files and ``KEY=VALUE`` overrides, read into dotted parameter values.

:func:`read_params_file` reads a ROS 2 parameters YAML file the way ``--ros-args
--params-file`` does: ``node_name: {ros__parameters: {...}}`` sections in file order, node
keys matched as ROS 2 matches them (``/**``, ``name``, ``/ns/name``, ``*`` and ``**``
wildcards), nested keys flattened to dotted names (:func:`flatten`).  :func:`parse_assignment`
reads one ``--set KEY=VALUE``.  Both read YAML numbers as ROS 2 does (``1e5`` is a double).
Neither validates: :class:`~ship_sim.config.Config` does.
"""
from __future__ import annotations

import fnmatch
import re
from typing import Any, Mapping, Sequence

import yaml

from ship_sim.errors import ParameterError


def flatten(tree: Mapping[str, Any], prefix: str = '') -> dict[str, Any]:
    """Flatten nested dicts to dotted names (``{'ocean': {'seed': 1}}`` -> ``ocean.seed``)."""
    flat: dict[str, Any] = {}
    for key, value in tree.items():
        name = f'{prefix}{key}'
        if isinstance(value, Mapping):
            flat.update(flatten(value, name + '.'))
        else:
            flat[name] = value
    return flat


def _node_pattern_matches(pattern: str, node_fqn: str) -> bool:
    """ROS 2 params-file node key matching: '/**', 'name', '/ns/name', '*' and '**' wildcards."""
    pattern = pattern.strip()
    if not pattern.startswith('/'):
        pattern = '/' + pattern
    if pattern == '/**':
        return True
    if pattern == node_fqn:
        return True
    # '**' matches any number of tokens, '*' exactly one.
    pat_tokens = pattern.strip('/').split('/')
    name_tokens = node_fqn.strip('/').split('/')
    return _match_tokens(pat_tokens, name_tokens)


def _match_tokens(pattern: Sequence[str], tokens: Sequence[str]) -> bool:
    if not pattern:
        return not tokens
    head, rest = pattern[0], pattern[1:]
    if head == '**':
        return any(_match_tokens(rest, tokens[i:]) for i in range(len(tokens) + 1))
    if not tokens:
        return False
    return fnmatch.fnmatchcase(tokens[0], head) and _match_tokens(rest, tokens[1:])


class _Loader(yaml.SafeLoader):
    """PyYAML's safe loader, reading exponent floats without a dot or sign as numbers.

    PyYAML follows YAML 1.1, where ``1e5`` and ``1.0e7`` are strings; YAML 1.2 and the ROS 2
    parameter parser read them as doubles, so ``fetch: 1e5`` means the same here as in ROS.
    """


_Loader.add_implicit_resolver(
    'tag:yaml.org,2002:float',
    re.compile(r'^[-+]?[0-9][0-9_]*(?:\.[0-9_]*)?[eE][-+]?[0-9]+$'), list('-+0123456789'))


def read_params_file(path: str, node_fqn: str = '/ship_sim') -> dict[str, Any]:
    """Read a ROS 2 parameters YAML file and return the dotted values meant for ``node_fqn``.

    Sections apply in file order, like ``--ros-args --params-file``; a later file overrides
    an earlier one.  Keys that are not parameters are left for :class:`Config` to refuse.
    """
    try:
        with open(path, encoding='utf-8') as stream:
            document = yaml.load(stream, Loader=_Loader)
    except FileNotFoundError:
        raise ParameterError(f"params file '{path}' does not exist.") from None
    except OSError as error:
        raise ParameterError(f"params file '{path}' cannot be read ({error.strerror}).") from None
    except UnicodeDecodeError:
        raise ParameterError(f"params file '{path}' is not UTF-8 text (expected a ROS 2 "
                             'parameters YAML file).') from None
    except yaml.YAMLError as error:
        mark = getattr(error, 'problem_mark', None)
        where = f' at line {mark.line + 1}' if mark is not None else ''
        raise ParameterError(f"params file '{path}' is not valid YAML{where}.") from None
    if document is None:
        return {}
    if not isinstance(document, Mapping):
        raise ParameterError(
            f"params file '{path}' expects 'node_name: ros__parameters: ...' sections.")
    values: dict[str, Any] = {}
    for node_key, section in document.items():
        if not isinstance(section, Mapping) or 'ros__parameters' not in section:
            raise ParameterError(
                f"params file '{path}' section '{node_key}' expects a 'ros__parameters' key.")
        if not _node_pattern_matches(str(node_key), node_fqn):
            continue
        params = section['ros__parameters'] or {}
        if not isinstance(params, Mapping):
            raise ParameterError(
                f"params file '{path}' section '{node_key}' expects parameters under "
                "'ros__parameters'.")
        values.update(flatten(params))
    return values


def parse_assignment(text: str) -> tuple[str, Any]:
    """Parse one ``KEY=VALUE`` override; VALUE is YAML (``[0.0, 0.0, 1.0]``, ``true``, ``3``)."""
    key, sep, raw = text.partition('=')
    key = key.strip()
    if not sep or not key:
        raise ParameterError(f"--set expects KEY=VALUE, got '{text}'.")
    try:
        value = yaml.load(raw, Loader=_Loader) if raw.strip() else ''
    except yaml.YAMLError:
        raise ParameterError(f"--set {key}: value '{raw}' is not valid YAML.") from None
    return key, value
