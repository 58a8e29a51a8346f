"""The packed layouts (ship_sim.dynamics.layout): one declaration each, used by name only.

- every layout's fields are disjoint and cover 0 .. size - 1 exactly, and its module
  constants (``S_POS``, ..., ``STATE_SIZE``) are the generated offsets, with no stray ones;
- the arrays the Simulation packs for the kernel have the layouts' sizes, and the kernel
  allocates its own packed arrays with the size constants;
- the kernel's source indexes the packed arrays with named fields only (no ``tri[a, 3]``).
"""
import ast
import pathlib

import numpy as np
import pytest

from ship_sim.config import Config
from ship_sim.dynamics import kernel, layout
from ship_sim.dynamics.layout import Field, Layout, LAYOUTS
from ship_sim.dynamics.simulation import Simulation

KERNEL_DIR = pathlib.Path(kernel.__file__).resolve().parent
#: Names the kernel gives its packed arrays (rot, tp, tv are plain 3-vectors / matrices).
PACKED = {'state', 'tri', 'verts', 'params', 'modes', 'out', 'winfo', 'acc', 'forcing'}


@pytest.mark.parametrize('size_name', sorted(LAYOUTS))
def test_fields_are_disjoint_and_cover_the_layout(size_name):
    lay = LAYOUTS[size_name]
    covered = np.zeros(lay.size, dtype=int)
    for field in lay.fields:
        covered[lay.span(field.name)] += 1
        assert lay.span(field.name).stop - lay.span(field.name).start == field.size
    assert covered.tolist() == [1] * lay.size          # no overlap, no gap
    assert getattr(layout, size_name) == lay.size


@pytest.mark.parametrize('size_name', sorted(LAYOUTS))
def test_module_constants_are_the_generated_offsets(size_name):
    lay = LAYOUTS[size_name]
    constants = lay.constants()
    assert len(constants) == len(lay.fields)
    for name, offset in constants.items():
        assert getattr(layout, name) == offset, name
        assert getattr(kernel, name) == offset, name       # the kernel's re-export
    stray = [name for name in vars(layout) if name.startswith(lay.prefix)
             and name not in constants]
    assert not stray


def test_prefixes_are_unique_and_every_constant_belongs_to_a_layout():
    prefixes = [lay.prefix for lay in LAYOUTS.values()]
    assert len(set(prefixes)) == len(prefixes)
    offsets = {name for lay in LAYOUTS.values() for name in lay.constants()}
    for name, value in vars(layout).items():
        if len(name) > 2 and name[1] == '_' and name[0].isupper() and isinstance(value, int):
            assert name in offsets, name


def test_layout_refuses_duplicate_and_empty_fields():
    with pytest.raises(ValueError):
        Layout('bad', 'B_', (Field('a', 1, ''), Field('a', 2, '')))
    with pytest.raises(ValueError):
        Layout('bad', 'B_', (Field('a', 0, ''),))
    lay = Layout('ok', 'K_', (Field('a', 2, ''), Field('b', 3, ''), Field('c', 1, '')))
    assert (lay.size, lay.offset('b'), lay.span('b'), lay.constants()) == (
        6, 2, slice(2, 5), {'K_A': 0, 'K_B': 2, 'K_C': 5})


def test_simulation_packs_arrays_of_the_layout_sizes():
    sim = Simulation(Config({'ship.mesh': 'builtin:box', 'ocean.spectrum': 'flat',
                             'ocean.grid_size': 4,
                             'hydrodynamics.model': 'thesis'}))   # linear appends its block
    inputs = sim.kernel_inputs()
    assert inputs['state'].shape == (layout.STATE_SIZE,)
    assert inputs['params'].shape == (layout.PARAM_SIZE,)
    assert inputs['modes'].shape == (layout.MODE_SIZE,) and inputs['modes'].dtype == np.int64
    assert inputs['tri'].shape[1] == layout.TRI_COLS
    assert inputs['verts'].shape == (inputs['tri'].shape[0], layout.VERTEX_COLS)
    out = np.zeros(layout.OUT_SIZE)
    state = inputs['state'].copy()
    kernel.advance_frame(state, inputs['tri'], inputs['verts'], inputs['tables'],
                         inputs['params'], inputs['modes'], inputs['drift_coef'],
                         inputs['kick_coef'],
                         np.zeros(1), np.zeros((1, 3)), np.zeros((1, 1)), np.zeros((1, 1)),
                         np.zeros((1, 1)), np.zeros((1, 1)), out)
    assert out[layout.O_EVALUATIONS] > 0.0


def _kernel_sources():
    return sorted(KERNEL_DIR.glob('*.py'))


def test_kernel_allocates_its_packed_arrays_with_the_size_constants():
    sizes = {name for name in LAYOUTS}
    found = set()
    for path in _kernel_sources():
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            if (isinstance(node, ast.Assign) and len(node.targets) == 1
                    and isinstance(node.targets[0], ast.Name)
                    and node.targets[0].id in PACKED and isinstance(node.value, ast.Call)):
                args = node.value.args
                assert len(args) == 1 and isinstance(args[0], ast.Name) \
                    and args[0].id in sizes, f'{path.name}:{node.lineno}'
                found.add(args[0].id)
    assert {'LOAD_SIZE', 'WIN_INFO_SIZE', 'CONTROL_SIZE'} <= found


def _literal_index(index) -> bool:
    parts = index.elts if isinstance(index, ast.Tuple) else [index]
    return any(isinstance(p, ast.Constant) and isinstance(p.value, int) for p in parts)


def test_kernel_indexes_packed_arrays_by_name_only():
    offences = []
    for path in _kernel_sources():
        for node in ast.walk(ast.parse(path.read_text(encoding='utf-8'))):
            if (isinstance(node, ast.Subscript) and isinstance(node.value, ast.Name)
                    and node.value.id in PACKED and _literal_index(node.slice)):
                offences.append(f'{path.name}:{node.lineno} {ast.unparse(node)}')
    assert not offences, '\n'.join(offences)
