"""load_hull: built-ins, every mesh format trimesh writes, cleaning, weights and broken inputs.

Truth: meshes written by trimesh's own exporters and measured by trimesh (volume), weights
painted by hand into files and vertex colours, and the thesis' mass rules.
"""
import numpy as np
import pytest
import trimesh

from ship_sim.config import Config
from ship_sim.errors import MeshError
from ship_sim.hull.loading import Hull, load_hull

FORMATS = ('obj', 'stl', 'ply', 'glb', 'gltf', 'off')


def _config(**values):
    return Config().replace({f'ship.{k}': v for k, v in values.items()})


def _sphere():
    return trimesh.creation.icosphere(subdivisions=2, radius=2.0)


def _one_sentence(message, *words):
    assert message.endswith('.') and '\n' not in message, message
    assert '. ' not in message.rstrip('.'), message
    for word in words:
        assert word in message, message


def _refused(config, *words):
    with pytest.raises(MeshError) as info:
        load_hull(config)
    _one_sentence(str(info.value), *words)
    return str(info.value)


@pytest.mark.parametrize('name', ['builtin:torus', 'builtin:box', 'builtin:cargo'])
def test_builtin_hulls_satisfy_the_contract(name):
    hull = load_hull(_config(mesh=name))
    assert isinstance(hull, Hull) and hull.name == name
    n_faces = len(hull.faces)
    assert hull.vertices.shape == (len(hull.vertex_weights), 3)
    assert hull.vertices.dtype == np.float64 and hull.faces.dtype == np.int64
    for field in ('centroids', 'normals'):
        assert getattr(hull, field).shape == (n_faces, 3)
    assert hull.areas.shape == hull.masses.shape == (n_faces,)
    np.testing.assert_allclose(np.linalg.norm(hull.normals, axis=1), 1.0, rtol=1e-12)
    # Outward: the divergence theorem gives trimesh's volume with a positive sign.
    assert hull.volume == pytest.approx(
        trimesh.Trimesh(hull.vertices, hull.faces, process=False).volume, rel=1e-12)
    assert hull.volume > 0.0
    assert hull.masses.sum() == pytest.approx(hull.total_mass, rel=1e-13)
    np.testing.assert_allclose(hull.inertia, hull.inertia.T)
    moments = np.linalg.eigvalsh(hull.inertia)
    assert moments.min() > 0.0 and moments[:2].sum() >= moments[2] * (1 - 1e-12)  # triangle
    assert hull.render_vertices.shape[1] == 3 and hull.render_faces.max() < len(
        hull.render_vertices)
    with pytest.raises(ValueError):
        hull.masses[0] = 0.0  # read-only arrays


def test_nominal_and_explicit_masses():
    assert load_hull(_config(mesh='builtin:torus')).total_mass == 500.0
    assert load_hull(_config(mesh='builtin:cargo')).total_mass == 1.2e7
    box = load_hull(_config(mesh='builtin:box', box_size=[8.0, 3.0, 2.0]))
    assert box.total_mass == pytest.approx(1020.0 * 8 * 3 * 2 / 2)
    heavy = load_hull(_config(mesh='builtin:torus', mass=750.0))
    assert heavy.total_mass == 750.0 and heavy.masses.sum() == pytest.approx(750.0)


def test_scale_keeps_the_nominal_density():
    small = load_hull(_config(mesh='builtin:box'))
    big = load_hull(_config(mesh='builtin:box', scale=2.0))
    assert big.volume == pytest.approx(8.0 * small.volume)
    assert big.total_mass == pytest.approx(8.0 * small.total_mass)
    np.testing.assert_allclose(big.render_vertices, 2.0 * small.render_vertices)


@pytest.mark.parametrize('ext', FORMATS)
def test_every_format_loads(tmp_path, ext):
    sphere = _sphere()
    path = tmp_path / f'sphere.{ext}'
    sphere.export(path)
    hull = load_hull(_config(mesh=str(path), mass=100.0))
    assert len(hull.faces) == len(sphere.faces)
    assert len(hull.vertices) == len(sphere.vertices)  # STL's split corners are welded
    assert hull.volume == pytest.approx(sphere.volume, rel=1e-6)
    assert np.abs(hull.center_of_mass).max() < 1e-6
    np.testing.assert_array_equal(hull.render_faces, hull.faces)  # '' -> the simulation mesh


def test_scale_applies_to_files(tmp_path):
    path = tmp_path / 'sphere_cm.stl'
    _sphere().apply_scale(100.0).export(path)  # centimetres
    hull = load_hull(_config(mesh=str(path), mass=1.0, scale=0.01))
    assert hull.volume == pytest.approx(_sphere().volume, rel=1e-6)


def test_scene_of_two_bodies_is_concatenated(tmp_path):
    scene = trimesh.Scene()
    scene.add_geometry(_sphere(), node_name='a',
                       transform=trimesh.transformations.translation_matrix([5, 0, 0]))
    scene.add_geometry(_sphere(), node_name='b',
                       transform=trimesh.transformations.translation_matrix([-5, 0, 0]))
    path = tmp_path / 'pair.glb'
    scene.export(path)
    hull = load_hull(_config(mesh=str(path), mass=10.0))
    assert len(hull.faces) == 2 * len(_sphere().faces)
    assert hull.volume == pytest.approx(2 * _sphere().volume, rel=1e-6)
    assert np.ptp(hull.vertices[:, 0]) == pytest.approx(14.0, rel=1e-6)  # transforms applied


CUBE_OBJ = '''v 0 0 0
v 1 0 0
v 1 1 0
v 0 1 0
v 0 0 1
v 1 0 1
v 1 1 1
v 0 1 1
f 1 4 3 2
f 5 6 7 8
f 1 2 6 5
f 2 3 7 6
f 3 4 8 7
f 4 1 5 8
'''


def test_polygons_are_triangulated_and_degenerate_or_duplicate_triangles_dropped(tmp_path):
    path = tmp_path / 'cube.obj'
    # After the six quads: a degenerate triangle and the same top triangle twice more (once
    # reversed); the quads' own triangulation must give the 12 triangles of a unit cube.
    path.write_text(CUBE_OBJ + 'f 1 2 2\nf 5 6 7\nf 7 6 5\n')
    hull = load_hull(_config(mesh=str(path), mass=1.0))
    assert len(hull.faces) == 12
    assert hull.volume == pytest.approx(1.0, rel=1e-12)
    np.testing.assert_allclose(hull.center_of_mass, [0.5, 0.5, 0.5], atol=1e-12)


def test_inverted_and_inconsistent_winding_is_fixed(tmp_path):
    sphere = _sphere()
    inverted = trimesh.Trimesh(sphere.vertices, sphere.faces[:, ::-1], process=False)
    mixed_faces = sphere.faces.copy()
    mixed_faces[::3] = mixed_faces[::3, ::-1]
    mixed = trimesh.Trimesh(sphere.vertices, mixed_faces, process=False)
    for name, mesh in (('inverted.ply', inverted), ('mixed.off', mixed)):
        path = tmp_path / name
        mesh.export(path)
        hull = load_hull(_config(mesh=str(path), mass=1.0))
        assert hull.volume == pytest.approx(sphere.volume, rel=1e-6), name  # float32 PLY
        radial = np.einsum('ij,ij->i', hull.normals, hull.centroids)
        assert np.all(radial > 0.0), name  # every normal points away from the centre


def test_each_body_of_a_multibody_mesh_is_turned_outward(tmp_path):
    a, b = _sphere(), _sphere().apply_translation([6.0, 0.0, 0.0])
    faces = np.concatenate([a.faces, b.faces[:, ::-1] + len(a.vertices)])  # b inside out
    path = tmp_path / 'two.off'
    trimesh.Trimesh(np.concatenate([a.vertices, b.vertices]), faces, process=False).export(path)
    hull = load_hull(_config(mesh=str(path), mass=2.0))
    assert hull.volume == pytest.approx(2.0 * a.volume, rel=1e-9)
    np.testing.assert_allclose(hull.center_of_mass, [3.0, 0.0, 0.0], atol=1e-9)


@pytest.mark.parametrize('ext', FORMATS)
def test_garbage_bytes_are_refused(tmp_path, ext):
    path = tmp_path / f'garbage.{ext}'
    path.write_bytes(np.random.default_rng(1).bytes(2000))
    _refused(_config(mesh=str(path), mass=1.0), str(path))


def test_broken_inputs_are_refused_in_one_sentence(tmp_path):
    _refused(_config(mesh=str(tmp_path / 'missing.obj'), mass=1.0), 'does not exist')
    empty = tmp_path / 'empty.stl'
    empty.write_bytes(b'')
    _refused(_config(mesh=str(empty), mass=1.0), 'empty')
    points = tmp_path / 'points.obj'
    points.write_text('v 0 0 0\nv 1 0 0\nv 0 1 0\n')
    _refused(_config(mesh=str(points), mass=1.0), 'no triangles')
    nan = tmp_path / 'nan.obj'
    nan.write_text(CUBE_OBJ.replace('v 1 1 1', 'v 1 nan 1'))
    _refused(_config(mesh=str(nan), mass=1.0), 'NaN')
    open_mesh = tmp_path / 'open.obj'
    open_mesh.write_text(CUBE_OBJ.rsplit('f ', 1)[0])  # one side missing
    _refused(_config(mesh=str(open_mesh), mass=1.0), 'not closed', 'boundary edges')
    text = tmp_path / 'notes.txt'
    text.write_text('hello')
    _refused(_config(mesh=str(text), mass=1.0), 'unsupported extension')
    cube = tmp_path / 'cube.obj'
    cube.write_text(CUBE_OBJ)
    _refused(_config(mesh=str(cube)), 'ship.mass')  # a file has no nominal mass
    _refused(_config(mesh='builtin:sphere'), 'builtin:torus')
    _refused(_config(mesh=''), 'ship.mesh')


def test_non_manifold_mesh_is_refused(tmp_path):
    path = tmp_path / 'fin.obj'
    path.write_text(CUBE_OBJ + 'v 0.5 0.5 -1\nf 1 2 9\n')  # a fin on a cube edge
    _refused(_config(mesh=str(path), mass=1.0), 'non-manifold')


def test_weight_files_paint_the_mass(tmp_path):
    sphere = _sphere()
    mesh_path = tmp_path / 'sphere.ply'
    sphere.export(mesh_path)
    weights = np.where(sphere.vertices[:, 0] > 0.0, 1.0, 0.0)
    uniform = load_hull(_config(mesh=str(mesh_path), mass=50.0))
    for ext in ('txt', 'csv', 'npy'):
        path = tmp_path / f'w.{ext}'
        if ext == 'npy':
            np.save(path, weights)
        else:
            np.savetxt(path, weights[None, :] if ext == 'csv' else weights,
                       delimiter=',' if ext == 'csv' else ' ')
        hull = load_hull(_config(mesh=str(mesh_path), mass=50.0, weights=str(path)))
        np.testing.assert_array_equal(hull.vertex_weights, weights)
        assert hull.masses.sum() == pytest.approx(50.0, rel=1e-13)
        assert hull.center_of_mass[0] > uniform.center_of_mass[0] + 0.5
        assert abs(hull.center_of_mass[2]) < 0.05


def test_weights_in_stored_vertex_order_follow_the_welding(tmp_path):
    # An STL stores three corners per triangle; weights in that order map onto the welded mesh.
    sphere = _sphere()
    path = tmp_path / 'sphere.stl'
    sphere.export(path)
    raw = trimesh.load(path, process=False)
    assert len(raw.vertices) == 3 * len(sphere.faces)
    weights = np.clip(0.5 + 0.25 * raw.vertices[:, 2], 0.0, 1.0)  # heavier up, a smooth field
    weight_path = tmp_path / 'w.npy'
    np.save(weight_path, weights)
    hull = load_hull(_config(mesh=str(path), mass=1.0, weights=str(weight_path)))
    np.testing.assert_allclose(hull.vertex_weights, 0.5 + 0.25 * hull.vertices[:, 2],
                               atol=1e-6)
    assert hull.center_of_mass[2] > 0.1
    # The same field written in the loaded hull's (welded) vertex order is accepted too.
    np.save(weight_path, 0.5 + 0.25 * hull.vertices[:, 2])
    again = load_hull(_config(mesh=str(path), mass=1.0, weights=str(weight_path)))
    np.testing.assert_allclose(again.vertex_weights, hull.vertex_weights, atol=1e-6)


def test_bad_weights_are_refused(tmp_path):
    mesh_path = tmp_path / 'sphere.ply'
    _sphere().export(mesh_path)
    n = len(_sphere().vertices)
    cases = {
        'short.npy': (np.ones(n - 1), 'vertices'),
        'big.npy': (np.full(n, 1.5), '[0, 1]'),
        'negative.npy': (np.full(n, -0.1), '[0, 1]'),
        'nan.npy': (np.full(n, np.nan), 'NaN'),
        'zero.npy': (np.zeros(n), 'zero'),
    }
    for name, (weights, words) in cases.items():
        np.save(tmp_path / name, weights)
        _refused(_config(mesh=str(mesh_path), mass=1.0, weights=str(tmp_path / name)), words)
    words = tmp_path / 'words.txt'
    words.write_text('one two three')
    _refused(_config(mesh=str(mesh_path), mass=1.0, weights=str(words)), 'one number')
    _refused(_config(mesh=str(mesh_path), mass=1.0, weights=str(tmp_path / 'nope.txt')),
             'does not exist')
    _refused(_config(mesh='builtin:torus', weights='nose_heavy'), 'builtin:cargo')
    _refused(_config(mesh='builtin:box', weights='vertex_colors'), 'vertex colours')
    _refused(_config(mesh=str(mesh_path), mass=1.0, weights='vertex_colors'), 'colours')
    _refused(_config(mesh='builtin:cargo', weights='heavy'), 'painting')


@pytest.mark.parametrize('ext', ['ply', 'obj', 'glb'])
def test_vertex_colour_weights_round_trip(tmp_path, ext):
    # An artist's grey-scale paint: white = weight 1, black = 0 (luma of the colour).
    sphere = _sphere()
    weights = np.clip((sphere.vertices[:, 0] + 2.0) / 4.0, 0.0, 1.0)
    grey = np.round(weights * 255.0).astype(np.uint8)
    sphere.visual.vertex_colors = np.column_stack([grey, grey, grey, np.full_like(grey, 255)])
    path = tmp_path / f'painted.{ext}'
    sphere.export(path)
    hull = load_hull(_config(mesh=str(path), mass=10.0, weights='vertex_colors'))
    np.testing.assert_allclose(hull.vertex_weights, weights, atol=0.5 / 255.0 + 1e-9)
    assert hull.center_of_mass[0] > 0.3
    # Pure red weighs its luma: 0.2126.
    sphere.visual.vertex_colors = np.tile([255, 0, 0, 255], (len(sphere.vertices), 1))
    sphere.export(path)
    red = load_hull(_config(mesh=str(path), mass=10.0, weights='vertex_colors'))
    np.testing.assert_allclose(red.vertex_weights, 0.2126)


def test_render_mesh_is_separate(tmp_path):
    cargo = load_hull(_config(mesh='builtin:cargo'))
    assert len(cargo.render_faces) < len(cargo.faces) / 5
    path = tmp_path / 'display.obj'
    trimesh.creation.box(extents=[200.0, 50.0, 30.0]).export(path)
    shown = load_hull(_config(mesh='builtin:torus', render_mesh=str(path), scale=0.5))
    assert len(shown.render_faces) == 12
    np.testing.assert_allclose(np.ptp(shown.render_vertices, axis=0), [100.0, 25.0, 15.0])
    assert len(shown.faces) == 800
    _refused(_config(mesh='builtin:torus', render_mesh=str(tmp_path / 'x.obj')), 'render_mesh')
