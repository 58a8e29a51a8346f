"""Headless previews of a run: the render mesh on the wave surface (matplotlib Agg 3-D).

Each frame draws the hull's render mesh at the simulated pose (thesis 2.6: p + R (v - c))
and a patch of the ocean around it, sampled from the same :class:`OceanSurface` (seeded, so
the sea of the run is rebuilt exactly), as flat-shaded polygons depth-sorted together
(painter's algorithm; good enough for a preview, no GPU or display needed).

Cameras: ``chase`` follows the centre of mass from a fixed bearing; ``fixed`` frames the
whole track once.  Output by extension: ``.png`` (one frame, the first chosen), ``.gif`` and
``.mp4`` (imageio / imageio-ffmpeg).
"""
from __future__ import annotations

import os
from typing import Any, Optional, Sequence

import numpy as np

from ship_sim.errors import ShipSimError
from ship_sim.io.plots import pyplot
from ship_sim.io.summary import world_vertices
from ship_sim.io.trajectory import load_run
from ship_sim.ocean.surface import OceanSurface

CAMERAS = ('chase', 'fixed')
SIZE = (1024, 576)   # px; both multiples of 16 for H.264
LIGHT = np.array([0.35, -0.45, 0.82]) / np.linalg.norm([0.35, -0.45, 0.82])
GRAZING = np.array([0.8, -0.35, 0.35]) / np.linalg.norm([0.8, -0.35, 0.35])
HULL_RGB = np.array([0.75, 0.3, 0.2])     # the node's hull marker colour
WATER_RGB = np.array([0.12, 0.36, 0.58])
WATER_CELLS = 64     # quads per side of the water patch
SKY_RGB = (0.86, 0.9, 0.95)


def parse_frames(text: str, count: int) -> range:
    """``A:B`` (B exclusive, either may be empty), ``A`` or ``''`` -> a range of frames."""
    if not text:
        return range(count)
    try:
        if ':' in text:
            first, _, last = text.partition(':')
            start = int(first) if first else 0
            stop = int(last) if last else count
        else:
            start = int(text)
            stop = start + 1
    except ValueError:
        raise ShipSimError(f"--frames expects A:B or A (frame numbers), got '{text}'.") from None
    if start < 0 or stop > count or start >= stop:
        raise ShipSimError(
            f'--frames expects 0 <= A < B <= {count} for this run, got {start}:{stop}.')
    return range(start, stop)


def _poly3d_collection() -> Any:
    """matplotlib's Poly3DCollection (imported on first use, as pyplot: matplotlib is slow
    to import)."""
    from mpl_toolkits.mplot3d.art3d import Poly3DCollection
    return Poly3DCollection


def _shade(normals: np.ndarray, rgb: np.ndarray, alpha: float,
           light_dir: np.ndarray = LIGHT, contrast: float = 0.65) -> np.ndarray:
    lengths = np.linalg.norm(normals, axis=1, keepdims=True)
    unit = normals / np.where(lengths > 0, lengths, 1.0)
    light = (1.0 - contrast) + contrast * np.clip(np.abs(unit @ light_dir), 0.0, 1.0)
    colors = np.clip(rgb[None, :] * light[:, None], 0.0, 1.0)
    return np.hstack([colors, np.full((len(colors), 1), alpha)])


class Renderer:
    """Draws frames of one run into RGB arrays (one reusable figure)."""

    def __init__(self, trajectory: Any, config: Any, hull: Any, camera: str = 'chase',
                 size: Sequence[int] = SIZE, ocean: Any = None) -> None:
        if camera not in CAMERAS:
            raise ShipSimError(f"--camera expects one of {', '.join(CAMERAS)}, got '{camera}'.")
        self.trajectory, self.config, self.hull, self.camera = trajectory, config, hull, camera
        self.ocean = OceanSurface(config) if ocean is None else ocean
        self.vertices = world_vertices(trajectory, hull.render_vertices, hull.center_of_mass)
        self.faces = np.asarray(hull.render_faces, dtype=np.int64)
        extent = float(np.ptp(hull.render_vertices, axis=0).max())
        self.half = max(0.8 * extent, 6.0)  # m, half width of the chase window
        if camera == 'fixed':
            lo = self.vertices.min(axis=(0, 1))
            hi = self.vertices.max(axis=(0, 1))
            self.fixed_center = 0.5 * (lo + hi)
            self.half = max(self.half, 0.6 * float(np.max(hi[:2] - lo[:2])))
        dpi = 100
        self._plt = pyplot()
        self.fig = self._plt.figure(figsize=(size[0] / dpi, size[1] / dpi), dpi=dpi)
        self.fig.patch.set_facecolor(SKY_RGB)
        self._label = self.fig.text(0.015, 0.955, '', fontsize=11, family='monospace')
        self.ax = self.fig.add_axes((-0.2, -0.3, 1.4, 1.55), projection='3d')  # crop margins

    def frame(self, k: int) -> np.ndarray:
        """RGB image (H, W, 3) uint8 of trajectory frame ``k``."""
        ax = self.ax
        ax.cla()
        ax.set_facecolor(SKY_RGB)
        t = float(self.trajectory.time[k])
        center = (self.trajectory.position[k] if self.camera == 'chase'
                  else self.fixed_center)
        half = self.half
        sea = float(self.ocean.sea_level)
        # water: a WATER_CELLS x WATER_CELLS patch of quads around the camera centre
        xs = np.linspace(center[0] - half, center[0] + half, WATER_CELLS + 1)
        ys = np.linspace(center[1] - half, center[1] + half, WATER_CELLS + 1)
        gx, gy = np.meshgrid(xs, ys)
        gz = self.ocean.sample(gx, gy, t)
        grid = np.stack([gx, gy, gz], axis=-1)
        quads = np.stack([grid[:-1, :-1], grid[:-1, 1:], grid[1:, 1:], grid[1:, :-1]], axis=2)
        quads = quads.reshape(-1, 4, 3)
        water_normals = np.cross(quads[:, 2] - quads[:, 0], quads[:, 3] - quads[:, 1])
        # a low sun so that wave slopes read (the water is nearly level at hull scale)
        water_colors = _shade(water_normals, WATER_RGB, 0.78, GRAZING, 1.0)
        # crests lighter, troughs darker (relative to the patch, so a mild sea still reads)
        zc = quads[:, :, 2].mean(axis=1)
        relief = np.clip((zc - zc.mean()) / (0.5 * np.ptp(zc) + 0.02), -1.0, 1.0)
        water_colors[:, :3] = np.clip(water_colors[:, :3] * (1.6 + 0.45 * relief[:, None]),
                                      0.0, 1.0)
        # hull triangles
        tris = self.vertices[k][self.faces]
        hull_normals = np.cross(tris[:, 1] - tris[:, 0], tris[:, 2] - tris[:, 0])
        hull_colors = _shade(hull_normals, HULL_RGB, 1.0)
        polys = list(quads) + list(tris)
        colors = np.vstack([water_colors, hull_colors])
        collection = _poly3d_collection()(polys, facecolors=colors, edgecolors=colors,
                                          linewidths=0.25)
        ax.add_collection3d(collection)
        z_half = max(0.35 * half, 1.0)
        z_mid = sea if self.camera == 'fixed' else 0.5 * (sea + center[2])
        ax.set_xlim(center[0] - half, center[0] + half)
        ax.set_ylim(center[1] - half, center[1] + half)
        ax.set_zlim(z_mid - z_half, z_mid + z_half)
        ax.set_box_aspect((1.0, 1.0, z_half / half), zoom=1.1)
        ax.view_init(elev=20.0, azim=-60.0)
        ax.set_axis_off()
        self._label.set_text(f'{self.hull.name}   frame {k}   t = {t:6.2f} s')
        self.fig.canvas.draw()
        return np.asarray(self.fig.canvas.buffer_rgba())[:, :, :3].copy()

    def close(self) -> None:
        self._plt.close(self.fig)


def render_run(run_dir: str, out: str, frames: str = '', camera: str = 'chase',
               step: int = 1, fps: Optional[float] = None, ocean: Any = None) -> str:
    """Render frames of a run directory to ``out`` (.png, .gif or .mp4); return the path."""
    extension = os.path.splitext(out)[1].lower()
    if extension not in ('.png', '.gif', '.mp4'):
        raise ShipSimError(f"--out expects a .png, .gif or .mp4 file, got '{out}'.")
    if step < 1:
        raise ShipSimError(f'--step expects a positive integer, got {step}.')
    if fps is not None and not fps > 0:
        raise ShipSimError(f'--fps expects a positive playback rate in frames/s, got {fps:g}.')
    trajectory, config, hull = load_run(run_dir)
    if hull is None:
        raise ShipSimError(f"run '{run_dir}': its hull (params.yaml ship.*) cannot be loaded.")
    chosen = parse_frames(frames, trajectory.frames)[::step]
    renderer = Renderer(trajectory, config, hull, camera, ocean=ocean)
    os.makedirs(os.path.dirname(os.path.abspath(out)), exist_ok=True)
    try:
        # imageio (and imageio-ffmpeg for .mp4) is optional: the export extra
        if extension == '.png':
            import imageio.v3 as iio
            iio.imwrite(out, renderer.frame(chosen[0]))
            return out
        rate = fps or float(config['solver.frame_rate']) / step
        import imageio.v2 as imageio
        if extension == '.gif':
            writer = imageio.get_writer(out, mode='I', duration=1.0 / rate, loop=0)
        else:
            writer = imageio.get_writer(out, fps=rate, codec='libx264', quality=7,
                                        pixelformat='yuv420p', macro_block_size=16)
        with writer:
            for k in chosen:
                writer.append_data(renderer.frame(k))
    finally:
        renderer.close()
    return out
