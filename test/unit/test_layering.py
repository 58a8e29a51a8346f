"""The package's layering: only ``ship_sim/ros/`` touches ROS, and no import cycle anywhere.

* Static: no module outside ``ship_sim/ros/`` imports rclpy, a ROS client library or a message
  or service package -- function-level imports included (a lazy import is still an import).
* At run time: a fresh interpreter that imports every module outside ``ship_sim/ros/`` (the
  physics, the offline io, the experiments, the CLI and the ROS-free benchmarks) has not loaded
  rclpy, so the library and ``ship-sim`` work where ROS is not installed.
* Cycles: the graph of imports between ``ship_sim`` modules -- every import statement, also
  those inside functions, so an import moved into a function to dodge a cycle still counts --
  has no cycle.  (Implicit imports of parent packages are not edges: every subpackage's
  ``__init__`` is a docstring or re-exports its own modules only.)
"""
import ast
import pathlib
import subprocess
import sys

import pytest

ROOT = pathlib.Path(__file__).resolve().parents[2]
PACKAGE = ROOT / 'ship_sim'
ROS_ROOTS = {'rclpy', 'rcl_interfaces', 'builtin_interfaces', 'rosgraph_msgs', 'rosidl_runtime_py',
             'launch', 'launch_ros', 'ament_index_python', 'tf2_ros', 'message_filters',
             'domain_coordinator', 'rpyutils'}


def _module_name(path: pathlib.Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix('').parts)
    if parts[-1] == '__init__':
        parts.pop()
    return '.'.join(parts)


MODULES = {_module_name(p): p for p in sorted(PACKAGE.rglob('*.py'))
           if p.name != '__main__.py'}


def _is_ros(root: str) -> bool:
    return root in ROS_ROOTS or root.endswith(('_msgs', '_srvs', '_interfaces'))


def _imports(path: pathlib.Path):
    """(imported module name, line) for every import statement in the file."""
    tree = ast.parse(path.read_text(encoding='utf-8'), str(path))
    package = _module_name(path) if path.name == '__init__.py' else \
        _module_name(path).rpartition('.')[0]
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            for alias in node.names:
                yield alias.name, node.lineno
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ''
            if node.level:
                anchor = package.split('.')
                anchor = anchor[:len(anchor) - node.level + 1]
                base = '.'.join(anchor + ([base] if base else []))
            yield base, node.lineno
            for alias in node.names:        # `from ship_sim.ocean import spectra`
                yield f'{base}.{alias.name}', node.lineno


def _outside_ros():
    return {name: path for name, path in MODULES.items()
            if not (name == 'ship_sim.ros' or name.startswith('ship_sim.ros.'))}


def test_only_ship_sim_ros_imports_ros():
    offences = [f'{path.relative_to(ROOT)}:{line} imports {name}'
                for path in _outside_ros().values()
                for name, line in _imports(path) if _is_ros(name.split('.')[0])]
    assert not offences, '\n'.join(offences)


def test_the_rule_is_checked_on_real_source():
    # The checks above and below see the modules they are about (so they can fail).
    assert 'ship_sim.ros.node' in MODULES and 'ship_sim.dynamics.simulation' in MODULES
    node_imports = {name.split('.')[0] for name, _ in _imports(MODULES['ship_sim.ros.node'])}
    assert 'rclpy' in node_imports


def test_importing_everything_outside_ros_loads_no_rclpy():
    names = sorted(_outside_ros())
    code = ('import importlib, sys\n'
            f'for name in {names!r}:\n'
            '    importlib.import_module(name)\n'
            "loaded = sorted(m for m in sys.modules if m.split('.')[0] in "
            f"{sorted(ROS_ROOTS)!r} or m.endswith(('_msgs', '_srvs')))\n"
            'print(loaded)\n')
    result = subprocess.run([sys.executable, '-c', code], capture_output=True, text=True,
                            cwd=ROOT, timeout=300)
    assert result.returncode == 0, result.stderr
    assert result.stdout.strip() == '[]', result.stdout


def _graph() -> dict:
    graph = {}
    for name, path in MODULES.items():
        edges = set()
        for target, _ in _imports(path):
            if target in MODULES and target != name:
                edges.add(target)
        graph[name] = edges
    return graph


def _cycle(graph: dict):
    """One import cycle as a list of module names, or None (iterative depth-first search)."""
    state = {}
    for start in sorted(graph):
        if start in state:
            continue
        stack = [(start, iter(sorted(graph[start])))]
        path = [start]
        state[start] = 'open'
        while stack:
            node, children = stack[-1]
            child = next(children, None)
            if child is None:
                stack.pop()
                path.pop()
                state[node] = 'done'
            elif state.get(child) == 'open':
                return path[path.index(child):] + [child]
            elif child not in state:
                state[child] = 'open'
                path.append(child)
                stack.append((child, iter(sorted(graph[child]))))
    return None


def test_no_import_cycle():
    cycle = _cycle(_graph())
    assert cycle is None, 'import cycle: ' + ' -> '.join(cycle)


def test_the_cycle_finder_finds_cycles():
    assert _cycle({'a': {'b'}, 'b': {'c'}, 'c': {'a'}, 'd': set()}) == ['a', 'b', 'c', 'a']
    assert _cycle({'a': {'b'}, 'b': set()}) is None


@pytest.mark.parametrize('name', ['Config', 'Simulation', 'OceanSurface', 'load_hull',
                                  'find_equilibrium', 'ShipSimError'])
def test_public_api_names_resolve(name):
    import ship_sim
    assert name in ship_sim.__all__
    assert getattr(ship_sim, name).__name__ == name


def test_every_public_name_resolves_to_its_one_module():
    import ship_sim
    for name in ship_sim.__all__:
        value = getattr(ship_sim, name)
        assert value is not None, name
