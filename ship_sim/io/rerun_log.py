"""A Rerun recording (``.rrd``) of a simulation: hull, sea, trajectory and forces in 3-D.

`Rerun <https://rerun.io>`_'s viewer (the ``rerun`` program of the ``rerun-sdk`` wheel, native
or in a browser) plays the file back on its timelines ``sim_time`` (s) and ``frame``.  Entities
(world = ENU, z up, m):

* ``world/ship`` -- the transform of ``base_link`` (the mesh origin) in the world, every
  frame: ``p_cm - R c`` and ``R`` (thesis 2.6, with c the model-frame centre of mass);
* ``world/ship/hull`` -- the render mesh in mesh coordinates (static), so the viewer moves it
  with ``world/ship``; ``world/ship/center_of_mass`` -- the centre of mass (static);
* ``world/sea`` -- the sea around the ship (:func:`ship_sim.io.sea_view.sea_mesh`, coloured
  by height) at ``sea_view.rate``;
* ``world/trajectory`` -- the centre of mass's path so far (at ``sea_view.rate``, at most
  :data:`MAX_TRAJECTORY_POINTS` points), ``world/force`` -- the hydrostatic force as an arrow
  at the centre of mass (length :data:`ARROW_LENGTH` x the hull's size per weight);
* ``plots/position``, ``plots/force``, ``plots/torque`` -- x, y, z time series (m, N, N m;
  torque about the centre of mass, world axes).

:class:`RerunLog` writes it; ``ship-sim run --rerun FILE`` (:class:`RerunWriter`) and the
node's ``rerun_path`` parameter use it.  ``rerun-sdk`` is the optional ``viewer`` extra.
"""
from __future__ import annotations

import argparse
import math
import os
from typing import Any, Optional

import numpy as np

from ship_sim.errors import ShipSimError
from ship_sim.geometry.rotation import rotation_matrix
from ship_sim.io.sea_view import height_colors, sea_mesh

APPLICATION_ID = 'ship_sim'
#: The path is logged in full up to this many points, then every k-th frame's point.
MAX_TRAJECTORY_POINTS = 2000
#: The force arrow of the ship's weight is this fraction of the hull's bounding-box diagonal.
ARROW_LENGTH = 0.5
HULL_RGB = (204, 204, 204)


def import_rerun() -> Any:
    """The ``rerun`` module, or one sentence saying how to install it."""
    try:
        import rerun
    except ImportError:
        raise ShipSimError('a Rerun recording needs the rerun-sdk package (the viewer '
                           "extra: pip install 'ship_sim[viewer]').") from None
    return rerun


def _vertex_normals(vertices: np.ndarray, triangles: np.ndarray) -> np.ndarray:
    """Area-weighted vertex normals (unit; +z where a vertex has no face) for shading."""
    corners = vertices[triangles]
    face = np.cross(corners[:, 1] - corners[:, 0], corners[:, 2] - corners[:, 0])
    normals = np.zeros_like(vertices)
    for k in range(3):
        np.add.at(normals, triangles[:, k], face)
    length = np.linalg.norm(normals, axis=1)
    normals[length == 0.0] = (0.0, 0.0, 1.0)
    length[length == 0.0] = 1.0
    return normals / length[:, None]


def _crossed(previous: Optional[float], now: float, rate: float) -> bool:
    """A logging instant k / rate (s) in (previous, now]; always at the first frame."""
    if rate <= 0.0:
        return False
    return previous is None or math.floor(now * rate + 1e-9) > math.floor(previous * rate + 1e-9)


class RerunLog:
    """Writes ``simulation``'s frames into the Rerun recording ``path`` (an ``.rrd`` file).

    Call :meth:`frame` with every state to record and :meth:`close` at the end (the file is
    complete only then).  Raises :class:`~ship_sim.errors.ShipSimError` when rerun-sdk is
    missing or the file cannot be written.
    """

    def __init__(self, path: str, simulation: Any, recording_name: str = APPLICATION_ID
                 ) -> None:
        rr = self._rr = import_rerun()
        directory = os.path.dirname(os.path.abspath(path))
        if not os.path.isdir(directory) or not os.access(directory, os.W_OK):
            raise ShipSimError(f"Rerun recording '{path}': its directory does not exist or "
                               'is not writable.')
        self._simulation = simulation
        self._path: list[np.ndarray] = []
        self._previous: Optional[float] = None
        self._stride = 1
        self._recording = rec = rr.RecordingStream(APPLICATION_ID)
        try:
            rec.save(path)   # no blueprint in the file: rerun 0.46 then fails to load it
        except Exception as error:   # rerun's own: a file that cannot be created
            raise ShipSimError(f"Rerun recording '{path}' cannot be written "
                               f'({str(error).splitlines()[0] if str(error) else error!r}).'
                               ) from None
        rec.send_recording_name(recording_name)
        hull = simulation.hull
        vertices = np.asarray(hull.render_vertices, dtype=float)
        faces = np.asarray(hull.render_faces, dtype=np.int64)
        extent = float(np.linalg.norm(np.ptp(vertices, axis=0))) or 1.0
        weight = float(hull.total_mass) * float(simulation.config['gravity'])
        self._arrow_scale = ARROW_LENGTH * extent / weight if weight > 0.0 else 0.0
        rec.log('world', rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
        rec.log('world/ship/hull', rr.Mesh3D(
            vertex_positions=vertices, triangle_indices=faces,
            vertex_normals=_vertex_normals(vertices, faces), albedo_factor=HULL_RGB),
            static=True)
        rec.log('world/ship/center_of_mass', rr.Points3D([hull.center_of_mass], radii=0.02 *
                                                         extent), static=True)
        for entity, unit in (('position', 'm'), ('force', 'N'), ('torque', 'N m')):
            rec.log(f'plots/{entity}', rr.SeriesLines(
                names=[f'{axis} ({unit})' for axis in 'xyz']), static=True)

    def frame(self, state: Any) -> None:
        """Log one frame: the ship's transform, the plots, and (when due) sea and path."""
        rr, rec = self._rr, self._recording
        time = float(state.time)
        rec.set_time('sim_time', duration=time)
        rec.set_time('frame', sequence=int(state.frame))
        position = np.asarray(state.position, dtype=float)
        orientation = np.asarray(state.orientation, dtype=float)   # x y z w, body -> world
        origin = position - rotation_matrix(orientation) @ np.asarray(
            self._simulation.hull.center_of_mass, dtype=float)    # thesis (2.6) at x = 0
        rec.log('world/ship', rr.Transform3D(translation=origin,
                                             quaternion=rr.Quaternion(xyzw=orientation)))
        force = np.asarray(state.force, dtype=float)
        rec.log('world/force', rr.Arrows3D(origins=[position],
                                           vectors=[force * self._arrow_scale]))
        rec.log('plots/position', rr.Scalars(position))
        rec.log('plots/force', rr.Scalars(force))
        rec.log('plots/torque', rr.Scalars(np.asarray(state.torque, dtype=float)))
        if int(state.frame) % self._stride == 0 or not self._path:
            self._path.append(position)
            if len(self._path) > MAX_TRAJECTORY_POINTS:   # keep every other point
                self._path = self._path[::2]
                self._stride *= 2
        config = self._simulation.config
        if _crossed(self._previous, time, config['sea_view.rate']):
            self._log_sea(time, position, config)
            path = self._path if self._path[-1] is position else self._path + [position]
            rec.log('world/trajectory', rr.LineStrips3D([np.array(path)]))
        self._previous = time

    def _log_sea(self, time: float, center: np.ndarray, config: Any) -> None:
        rr, ocean = self._rr, self._simulation.ocean
        mesh = sea_mesh(self._simulation.wave_height_grid(time), ocean.cell_size, center,
                        config['sea_view.size'], config['sea_view.resolution'])
        colors = height_colors(mesh.vertices[:, 2], ocean.sea_level, ocean.hs_grid)
        self._recording.log('world/sea', rr.Mesh3D(
            vertex_positions=mesh.vertices, triangle_indices=mesh.triangles,
            vertex_normals=_vertex_normals(mesh.vertices, mesh.triangles),
            vertex_colors=(255.0 * colors).astype(np.uint8)))

    def close(self) -> None:
        """Flush and close the file (idempotent)."""
        if self._recording is not None:
            self._recording.flush()
            self._recording.disconnect()
            self._recording = None


class RerunWriter:
    """``ship-sim run`` writer: ``--rerun FILE`` records the run for the Rerun viewer."""

    def __init__(self, args: argparse.Namespace) -> None:
        self.path = args.rerun
        self.log: Optional[RerunLog] = None

    @classmethod
    def add_arguments(cls, parser: argparse.ArgumentParser) -> None:
        parser.add_argument('--rerun', metavar='FILE', default=None,
                            help='Also write a Rerun recording (.rrd: hull, sea around the '
                                 'ship, trajectory, forces; needs the viewer extra). Open it '
                                 'with: rerun FILE.')

    @classmethod
    def enabled(cls, args: argparse.Namespace) -> bool:
        return bool(getattr(args, 'rerun', None))

    def open(self, out_dir: str, sim: Any) -> None:
        self.log = RerunLog(self.path, sim, recording_name=os.path.basename(
            os.path.abspath(out_dir)))

    def write(self, state: Any) -> None:
        self.log.frame(state)

    def close(self) -> None:
        if self.log is not None:
            self.log.close()
