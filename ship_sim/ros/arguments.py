"""The parameter names a node's ROS arguments set (no rclpy here).

rclpy applies a parameter override only to a parameter the node declares and drops the others
silently, so a typo in a params file or a ``-p`` rule would go unnoticed; the node names such
names once.  rclpy keeps the overrides it parsed private, so they are read here from the
arguments themselves -- the same ones rcl parses -- with the grammar of ROS 2 command lines:

* ``--ros-args`` opens a section of ROS arguments, ``--`` closes it (several may appear);
* ``-p`` / ``--param NAME:=VALUE`` sets one parameter (a rule with a node prefix,
  ``node:NAME:=VALUE``, is left out: rcl does not apply it to our node either);
* ``--params-file FILE`` sets the parameters of the file's sections that match the node's
  fully qualified name, read with :func:`ship_sim.config.read_params_file` (the reader of
  ``ship-sim run --params-file``).
"""
from __future__ import annotations

from typing import Iterator, Sequence

from ship_sim.config import read_params_file
from ship_sim.errors import ShipSimError

ROS_ARGS = '--ros-args'
END_OF_ROS_ARGS = '--'
PARAM_FLAGS = ('-p', '--param')
PARAMS_FILE_FLAG = '--params-file'


def ros_rules(arguments: Sequence[str]) -> Iterator[tuple[str, str]]:
    """(flag, value) of every parameter rule and params file inside ``--ros-args`` sections."""
    inside = False
    flag = None
    for token in arguments:
        if token == ROS_ARGS:
            inside, flag = True, None
        elif not inside:
            continue
        elif token == END_OF_ROS_ARGS:
            inside, flag = False, None
        elif flag is not None:
            yield flag, token
            flag = None
        elif token in PARAM_FLAGS or token == PARAMS_FILE_FLAG:
            flag = token


def parameter_names(arguments: Sequence[str], node_fqn: str) -> set[str]:
    """Names of the parameters ``arguments`` set for the node ``node_fqn`` (``/ns/name``)."""
    names: set[str] = set()
    for flag, value in ros_rules(arguments):
        if flag == PARAMS_FILE_FLAG:
            try:
                names.update(read_params_file(value, node_fqn))
            except ShipSimError:  # rcl reads the file too, and refuses what it cannot parse
                continue
        else:
            name, assigns, _ = value.partition(':=')
            if assigns and ':' not in name:
                names.add(name)
    return names
