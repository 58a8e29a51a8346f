"""Previews and plots are real images: the hull and the water show, frame counts are right."""
import subprocess
import sys

import imageio.v3 as iio
import numpy as np
import pytest
from scipy.spatial.transform import Rotation

from ship_sim.config import Config
from ship_sim.errors import ShipSimError
from ship_sim.io import plots
from ship_sim.io.render import HULL_RGB, parse_frames
from ship_sim.io.trajectory import COLUMNS, load_run

FRAMES = 12


@pytest.fixture(scope='module')
def run_dir(tmp_path_factory):
    path = tmp_path_factory.mktemp('run')
    config = Config({'ship.mesh': 'builtin:torus', 'ocean.grid_size': 64})
    (path / 'params.yaml').write_text(config.to_params_yaml())
    t = np.arange(FRAMES) / 20.0
    data = np.zeros((FRAMES, len(COLUMNS)))
    data[:, 0] = t
    data[:, 1] = 2.0 * t
    data[:, 3] = 0.1 * np.sin(4 * t)
    data[:, 4:8] = Rotation.from_euler('xyz', np.stack([0.3 * t, 0.1 * t, t], 1)).as_quat()
    data[:, 16] = 4900.0 + 100 * np.sin(4 * t)
    np.savetxt(path / 'trajectory.csv', data, delimiter=',', header=','.join(COLUMNS),
               comments='')
    return path


def _cli(*args):
    result = subprocess.run([sys.executable, '-m', 'ship_sim.cli', *map(str, args)],
                            capture_output=True, text=True, timeout=180)
    return result


def _hull_fraction(image):
    """Fraction of pixels close to the hull's colour family (reddish, lit or shaded)."""
    rgb = image[:, :, :3].astype(float) / 255.0
    red = rgb[:, :, 0]
    return float(np.mean((red > rgb[:, :, 2] + 0.15) & (red > rgb[:, :, 1] + 0.1)))


def test_png_preview_shows_the_hull_on_the_water(run_dir, tmp_path):
    out = tmp_path / 'frame.png'
    result = _cli('render', run_dir, '--out', out, '--frames', '5')
    assert result.returncode == 0, result.stderr
    image = iio.imread(out)
    assert image.shape[:2] == (576, 1024)
    assert image.std() > 10  # not blank
    assert HULL_RGB[0] > HULL_RGB[2] + 0.15  # the hull is drawn reddish ...
    assert 0.005 < _hull_fraction(image) < 0.5
    blue = image[:, :, 2].astype(int) - image[:, :, 0].astype(int)
    assert np.mean(blue > 40) > 0.1  # ... on a water surface filling a good part of the frame


def test_gif_and_mp4_have_the_chosen_frames(run_dir, tmp_path):
    gif = tmp_path / 'p.gif'
    assert _cli('render', run_dir, '--out', gif, '--frames', '2:6').returncode == 0
    assert iio.imread(gif, index=None).shape[0] == 4
    mp4 = tmp_path / 'p.mp4'
    result = _cli('render', run_dir, '--out', mp4, '--camera', 'fixed', '--step', '2')
    assert result.returncode == 0, result.stderr
    frames = iio.imread(mp4, index=None, plugin='pyav') if _has_pyav() else _ffmpeg_frames(mp4)
    assert len(frames) == FRAMES // 2


def _has_pyav():
    try:
        import av  # noqa: F401
    except ImportError:
        return False
    return True


def _ffmpeg_frames(path):
    import imageio.v2 as imageio
    with imageio.get_reader(str(path), format='FFMPEG') as reader:
        return [frame for frame in reader]


def test_frame_ranges_are_checked():
    assert list(parse_frames('2:5', 10)) == [2, 3, 4]
    assert list(parse_frames(':3', 10)) == [0, 1, 2]
    assert list(parse_frames('7', 10)) == [7]
    with pytest.raises(ShipSimError, match='--frames'):
        parse_frames('5:50', 10)
    with pytest.raises(ShipSimError, match='--frames'):
        parse_frames('a:b', 10)


def test_bad_output_extension_is_a_user_error(run_dir, tmp_path):
    result = _cli('render', run_dir, '--out', tmp_path / 'x.avi')
    assert result.returncode == 2 and '.png, .gif or .mp4' in result.stderr
    result = _cli('render', run_dir, '--out', tmp_path / 'x.gif', '--fps', '-3')
    assert result.returncode == 2 and '--fps' in result.stderr


def test_plots_are_written_and_not_blank(run_dir, tmp_path):
    trajectory, config, hull = load_run(str(run_dir))
    paths = plots.plot_all(trajectory, str(tmp_path), hull, config)
    assert [p.rsplit('/', 1)[-1] for p in paths] == ['motion.png', 'forces.png', 'track.png']
    for path in paths:
        image = iio.imread(path)
        assert image.shape[0] > 300 and image.shape[1] > 300
        # lines drawn: a fair number of pixels are neither white nor near-white
        assert np.mean(image[:, :, :3].min(axis=2) < 200) > 0.01
