"""Centroid masses (thesis 2.20-2.23), centre of mass, inertia (thesis 2.4) vs independent truth.

Truth here: the thesis formulas evaluated in a plain per-triangle loop, the parallel-axis
theorem, point masses with hand-computed moments, and the analytic thin-shell inertia of a box.
"""
import numpy as np
import pytest

from ship_sim.errors import MeshError
from ship_sim.geometry.mesh import triangle_geometry
from ship_sim.hull.builtin import box_mesh
from ship_sim.hull.mass import center_of_mass, centroid_masses, inertia_tensor


def _box(size=(10.0, 4.0, 2.0)):
    vertices, faces = box_mesh(size)
    centroids, _, areas = triangle_geometry(vertices, faces)
    return vertices, faces, centroids, areas


def _thesis_loop(faces, areas, total_mass, weights):
    """Thesis (2.21)-(2.23) written out triangle by triangle."""
    total_area = sum(areas)
    d = 0.0
    for face, area in zip(faces, areas):
        d += area * (weights[face[0]] + weights[face[1]] + weights[face[2]])  # (2.21)
    w_prime = [w * total_area / d for w in weights]  # (2.22)
    return np.array([total_mass / total_area * (w_prime[f[0]] + w_prime[f[1]] + w_prime[f[2]])
                     * area for f, area in zip(faces, areas)])  # (2.23)


def test_uniform_masses_are_proportional_to_area_and_sum_to_total():
    _, faces, _, areas = _box()
    areas = areas * np.linspace(0.5, 1.5, len(areas))  # unequal areas make the test bite
    masses = centroid_masses(faces, areas, 1234.5)
    assert masses.sum() == pytest.approx(1234.5, rel=1e-14)
    np.testing.assert_allclose(masses / areas, 1234.5 / areas.sum(), rtol=1e-12)  # (2.20)


def test_painted_masses_match_the_thesis_formulas_and_sum_exactly():
    vertices, faces, _, areas = _box()
    rng = np.random.default_rng(3)
    weights = rng.uniform(0.0, 1.0, len(vertices))
    masses = centroid_masses(faces, areas, 5.0e6, weights)
    np.testing.assert_allclose(masses, _thesis_loop(faces, areas, 5.0e6, weights), rtol=1e-10)
    assert masses.sum() == pytest.approx(5.0e6, rel=1e-14)


def test_constant_painting_equals_uniform():
    vertices, faces, _, areas = _box()
    np.testing.assert_allclose(centroid_masses(faces, areas, 7.0, np.full(len(vertices), 0.3)),
                               centroid_masses(faces, areas, 7.0), rtol=1e-12)


def test_painting_moves_the_center_of_mass_toward_the_paint():
    vertices, faces, centroids, areas = _box()
    uniform = center_of_mass(centroids, centroid_masses(faces, areas, 100.0))
    bow = np.where(vertices[:, 0] > 2.0, 1.0, 0.1)
    low = np.where(vertices[:, 2] < 0.0, 1.0, 0.2)
    com_bow = center_of_mass(centroids, centroid_masses(faces, areas, 100.0, bow))
    com_low = center_of_mass(centroids, centroid_masses(faces, areas, 100.0, low))
    assert abs(uniform).max() < 1e-9
    assert com_bow[0] > 1.0 and abs(com_bow[1]) < 1e-3  # triangulation not mirror-exact
    assert com_low[2] < -0.2 and abs(com_low[0]) < 1e-3


def test_inertia_of_point_masses():
    # Two 3 kg masses at (+-2, 0, 0) and one 6 kg at (0, 0, 1), about the origin by hand.
    centroids = np.array([[2.0, 0.0, 0.0], [-2.0, 0.0, 0.0], [0.0, 0.0, 1.0]])
    masses = np.array([3.0, 3.0, 6.0])
    expected = np.diag([6.0 * 1.0, 2 * 3.0 * 4.0 + 6.0, 2 * 3.0 * 4.0])
    np.testing.assert_allclose(inertia_tensor(centroids, masses, np.zeros(3)), expected,
                               atol=1e-12)
    np.testing.assert_allclose(center_of_mass(centroids, masses), [0.0, 0.0, 0.5])


def test_parallel_axis_theorem():
    rng = np.random.default_rng(5)
    points = rng.normal(size=(50, 3))
    masses = rng.uniform(1.0, 2.0, 50)
    com = center_of_mass(points, masses)
    offset = np.array([1.0, -2.0, 0.5])
    shift = com - offset
    steiner = masses.sum() * (shift @ shift * np.eye(3) - np.outer(shift, shift))
    np.testing.assert_allclose(inertia_tensor(points, masses, offset),
                               inertia_tensor(points, masses, com) + steiner, rtol=1e-12)


@pytest.mark.parametrize('size', [(10.0, 4.0, 2.0), (3.0, 7.0, 5.0)])
def test_box_inertia_matches_the_thin_shell_formula(size):
    # Mass lives on the surface: a closed box shell of uniform areal density sigma.  A plate
    # a x b (mass m) has I = m (a^2 + b^2) / 12 about its normal axis and m b^2 / 12 about the
    # in-plane axis parallel to a; Steiner adds m d^2 for the plates' offsets d from the centre.
    length, beam, height = size
    vertices, faces, centroids, areas = _box(size)
    total = 1000.0
    masses = centroid_masses(faces, areas, total)
    sigma = total / (2.0 * (length * beam + length * height + beam * height))
    m_x, m_y, m_z = sigma * beam * height, sigma * length * height, sigma * length * beam

    def axis(a, b, c, m_a, m_b, m_c):  # moment about axis a; plates normal to a, b, c
        return 2.0 * (m_a * (b ** 2 + c ** 2) / 12.0
                      + m_b * (c ** 2 / 12.0 + (b / 2.0) ** 2)
                      + m_c * (b ** 2 / 12.0 + (c / 2.0) ** 2))

    expected = np.diag([axis(length, beam, height, m_x, m_y, m_z),
                        axis(beam, length, height, m_y, m_x, m_z),
                        axis(height, length, beam, m_z, m_x, m_y)])
    inertia = inertia_tensor(centroids, masses, center_of_mass(centroids, masses))
    # Point masses at centroids miss each triangle's own second moment: O(edge^2) ~ 0.5 %.
    np.testing.assert_allclose(np.diag(inertia), np.diag(expected), rtol=1e-2)
    assert np.abs(inertia - np.diag(np.diag(inertia))).max() < 1e-4 * inertia.max()


@pytest.mark.parametrize('weights, words', [
    (np.full(10, np.nan), 'NaN'),
    (np.full(10, 2.0), '[0, 1]'),
    (np.full(10, -0.5), '[0, 1]'),
    (np.zeros(10), 'zero'),
    (np.ones(3), 'one number per vertex'),
])
def test_bad_weights_are_refused_in_one_sentence(weights, words):
    faces = np.array([[0, 1, 2], [0, 2, 3], [4, 5, 6], [7, 8, 9]])
    areas = np.ones(4)
    with pytest.raises(MeshError) as info:
        centroid_masses(faces, areas, 1.0, weights)
    message = str(info.value)
    assert words in message and message.endswith('.') and '\n' not in message


@pytest.mark.parametrize('mass', [0.0, -1.0, float('nan')])
def test_bad_total_mass_is_refused(mass):
    with pytest.raises(MeshError, match='total mass'):
        centroid_masses(np.array([[0, 1, 2]]), np.ones(1), mass)


def test_bad_areas_and_faces_are_refused():
    with pytest.raises(MeshError, match='areas'):
        centroid_masses(np.array([[0, 1, 2]]), np.ones(2), 1.0)
    with pytest.raises(MeshError, match='zero total area'):
        centroid_masses(np.array([[0, 1, 2]]), np.zeros(1), 1.0)
    with pytest.raises(MeshError, match='integer'):
        centroid_masses(np.array([[0.0, 1.0, 2.0]]), np.ones(1), 1.0)
