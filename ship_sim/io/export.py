"""Per-frame rigid transforms of the render mesh for DCC tools: USD, .chan, CSV and glTF.

The transform of frame ``k`` maps render-mesh MODEL coordinates to the world (thesis 2.6)::

    x_world = R_k x_model + t_k,    t_k = p_k - R_k c_model

with ``p_k`` the centre of mass and ``R_k`` the rotation of ``trajectory.csv`` and ``c_model``
the hull's centre of mass in model coordinates.  So the render mesh is imported unchanged
(pivot at its own origin) and the exported translate/rotate put it where the simulation had it.

Axes.  The simulation world is ROS ENU, z up (x east, y north).  Maya, Houdini, Nuke and glTF
are y up; ``up='y'`` converts with the proper rotation ``C``: (x, y, z) -> (x, z, -y) (the bow
axis x stays x, world up z becomes y, north y becomes -z), i.e. ``R' = C R C^T``,
``t' = C t`` and mesh points ``C x``.  Defaults: USD keeps z up and says so in the stage
metadata (``upAxis = "Z"``: usdview and Omniverse orient by it, Houdini takes it as a hint
only, so Houdini and Maya users export with ``up='y'``); ``.chan`` and glTF default to y up
(glTF requires it); CSV stays in the simulation frame.

Frames.  Trajectory frame 0 (t = 0) is DCC frame ``start_frame`` (default 1); USD time codes
are those frame numbers with ``timeCodesPerSecond = framesPerSecond = solver.frame_rate``.
"""
from __future__ import annotations

from dataclasses import dataclass
import os
from typing import Any, Optional

import numpy as np
from scipy.spatial.transform import Rotation

from ship_sim.errors import ShipSimError
from ship_sim.geometry.rotation import quaternion_matrices
from ship_sim.io.trajectory import load_run, Trajectory
from ship_sim.ocean.surface import OceanSurface

FORMATS = ('usd', 'chan', 'csv', 'gltf')
USD_EXTENSIONS = ('.usd', '.usda', '.usdc')  # what Usd.Stage.CreateNew can write
DEFAULT_UP = {'usd': 'z', 'chan': 'y', 'csv': 'z', 'gltf': 'y'}
Z_TO_Y = np.array([[1.0, 0.0, 0.0], [0.0, 0.0, 1.0], [0.0, -1.0, 0.0]])  # ENU -> y up
CHAN_ORDER = 'xyz'  # extrinsic x then y then z: R = Rz Ry Rx (Houdini/Maya default 'xyz')


@dataclass(frozen=True)
class Transforms:
    """Model -> world rigid transforms, one per frame, in one axis convention."""

    frames: np.ndarray       # (n,) DCC frame numbers
    time: np.ndarray         # (n,) s
    rotation: np.ndarray     # (n, 3, 3)
    translation: np.ndarray  # (n, 3) m
    up: str                  # 'z' (simulation ENU) or 'y'

    def quaternions(self) -> np.ndarray:
        """(n, 4) unit quaternions x, y, z, w, sign-continuous between frames."""
        q = Rotation.from_matrix(self.rotation).as_quat()
        for k in range(1, len(q)):
            if np.dot(q[k], q[k - 1]) < 0:
                q[k] = -q[k]
        return q


def run_transforms(trajectory: Trajectory, center_of_mass: np.ndarray, up: str = 'z',
                   start_frame: int = 1) -> Transforms:
    """Transforms of the render mesh for every trajectory frame (see the module docstring)."""
    rotation = quaternion_matrices(trajectory.orientation)
    translation = trajectory.position - rotation @ np.asarray(center_of_mass, dtype=float)
    if up == 'y':
        rotation = Z_TO_Y @ rotation @ Z_TO_Y.T
        translation = translation @ Z_TO_Y.T
    elif up != 'z':
        raise ShipSimError(f"export up axis expects 'y' or 'z', got '{up}'.")
    frames = start_frame + np.arange(trajectory.frames)
    return Transforms(frames, trajectory.time.copy(), rotation, translation, up)


def mesh_points(vertices: np.ndarray, up: str) -> np.ndarray:
    """Render-mesh model points in the export's axis convention."""
    vertices = np.asarray(vertices, dtype=float)
    return vertices @ Z_TO_Y.T if up == 'y' else vertices.copy()


def euler_degrees(rotation: np.ndarray) -> np.ndarray:
    """(n, 3) rx, ry, rz in degrees (R = Rz Ry Rx), unwrapped so curves do not jump 360."""
    angles = Rotation.from_matrix(rotation).as_euler(CHAN_ORDER, degrees=True)
    return np.degrees(np.unwrap(np.radians(angles), axis=0))


# --- writers ---------------------------------------------------------------------------------

def write_chan(transforms: Transforms, path: str) -> None:
    """Nuke/Houdini ``.chan``: ``frame tx ty tz rx ry rz`` per line, degrees, order xyz."""
    euler = euler_degrees(transforms.rotation)
    with open(path, 'w', encoding='utf-8') as stream:
        for frame, t, r in zip(transforms.frames, transforms.translation, euler):
            stream.write(f'{int(frame)} ' + ' '.join(f'{v:.9g}' for v in (*t, *r)) + '\n')


def write_csv(transforms: Transforms, trajectory: Trajectory, path: str) -> None:
    """CSV with rotation vectors (axis * angle, rad; thesis 2.6) and the COM position."""
    rotvec = Rotation.from_matrix(transforms.rotation).as_rotvec()
    com = trajectory.position @ Z_TO_Y.T if transforms.up == 'y' else trajectory.position
    header = 'frame,time,tx,ty,tz,rvx,rvy,rvz,com_x,com_y,com_z'
    rows = np.column_stack([transforms.frames, transforms.time, transforms.translation,
                            rotvec, com])
    np.savetxt(path, rows, delimiter=',', header=header, comments='',
               fmt=['%d'] + ['%.9g'] * 10)


def ocean_patch(trajectory: Trajectory, ocean: Any, cells: int, margin: float
                ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Grid covering the track (+ margin, m): x (n+1,), y (n+1,), heights (frames, n+1, n+1)
    sampled from the run's (seeded, rebuilt) ocean, world z including the sea level."""
    lo = trajectory.position[:, :2].min(axis=0) - margin
    hi = trajectory.position[:, :2].max(axis=0) + margin
    side = float(np.max(hi - lo))
    center = 0.5 * (lo + hi)
    xs = np.linspace(center[0] - side / 2, center[0] + side / 2, cells + 1)
    ys = np.linspace(center[1] - side / 2, center[1] + side / 2, cells + 1)
    gx, gy = np.meshgrid(xs, ys)
    heights = np.stack([ocean.sample(gx, gy, float(t)) for t in trajectory.time])
    return xs, ys, heights


def grid_faces(cells: int) -> np.ndarray:
    """(cells^2, 4) counter-clockwise (seen from +z) quads of a (cells+1)^2 row-major grid."""
    i, j = np.meshgrid(np.arange(cells), np.arange(cells), indexing='ij')
    first = (i * (cells + 1) + j).ravel()
    return np.stack([first, first + 1, first + cells + 2, first + cells + 1], axis=1)


def write_usd(transforms: Transforms, vertices: np.ndarray, faces: np.ndarray, path: str,
              frame_rate: float, name: str = 'Ship',
              ocean: Optional[tuple[np.ndarray, np.ndarray, np.ndarray]] = None) -> None:
    """USD stage: /Ship (Xform, animated translate + orient) over /Ship/Hull (Mesh); with
    ``ocean`` (from :func:`ocean_patch`) also /Ocean, a grid Mesh with time-sampled points."""
    try:  # usd-core is optional (the export extra)
        from pxr import Gf, Sdf, Usd, UsdGeom, Vt
    except ImportError:
        raise ShipSimError("export --format usd needs usd-core (pip install 'usd-core').")
    if os.path.exists(path):
        os.remove(path)
    stage = Usd.Stage.CreateNew(path)
    UsdGeom.SetStageUpAxis(stage, UsdGeom.Tokens.z if transforms.up == 'z'
                           else UsdGeom.Tokens.y)
    UsdGeom.SetStageMetersPerUnit(stage, 1.0)
    stage.SetTimeCodesPerSecond(frame_rate)
    stage.SetFramesPerSecond(frame_rate)
    stage.SetStartTimeCode(float(transforms.frames[0]))
    stage.SetEndTimeCode(float(transforms.frames[-1]))
    xform = UsdGeom.Xform.Define(stage, Sdf.Path(f'/{name}'))
    stage.SetDefaultPrim(xform.GetPrim())
    translate = xform.AddTranslateOp(UsdGeom.XformOp.PrecisionDouble)
    orient = xform.AddOrientOp(UsdGeom.XformOp.PrecisionDouble)
    for frame, t, q in zip(transforms.frames, transforms.translation,
                           transforms.quaternions()):
        code = Usd.TimeCode(float(frame))
        translate.Set(Gf.Vec3d(*map(float, t)), code)
        orient.Set(Gf.Quatd(float(q[3]), Gf.Vec3d(*map(float, q[:3]))), code)
    mesh = UsdGeom.Mesh.Define(stage, Sdf.Path(f'/{name}/Hull'))
    points = mesh_points(vertices, transforms.up)
    mesh.CreatePointsAttr(Vt.Vec3fArray.FromNumpy(points.astype(np.float32)))
    mesh.CreateFaceVertexCountsAttr(Vt.IntArray([3] * len(faces)))
    mesh.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(
        np.asarray(faces, dtype=np.int32).ravel()))
    mesh.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
    mesh.CreateOrientationAttr(UsdGeom.Tokens.rightHanded)
    lo, hi = points.min(axis=0), points.max(axis=0)
    mesh.CreateExtentAttr(Vt.Vec3fArray([Gf.Vec3f(*map(float, lo)), Gf.Vec3f(*map(float, hi))]))
    if ocean is not None:
        xs, ys, heights = ocean
        cells = len(xs) - 1
        sea = UsdGeom.Mesh.Define(stage, Sdf.Path('/Ocean'))
        quads = grid_faces(cells)
        sea.CreateFaceVertexCountsAttr(Vt.IntArray([4] * len(quads)))
        sea.CreateFaceVertexIndicesAttr(Vt.IntArray.FromNumpy(quads.astype(np.int32).ravel()))
        sea.CreateSubdivisionSchemeAttr(UsdGeom.Tokens.none)
        gx, gy = np.meshgrid(xs, ys)
        attr = sea.CreatePointsAttr()
        for frame, z in zip(transforms.frames, heights):
            world = np.stack([gx.ravel(), gy.ravel(), z.ravel()], axis=1)
            attr.Set(Vt.Vec3fArray.FromNumpy(mesh_points(world, transforms.up).astype(
                np.float32)), Usd.TimeCode(float(frame)))
    stage.GetRootLayer().Save()


def write_gltf(transforms: Transforms, vertices: np.ndarray, faces: np.ndarray, path: str,
               name: str = 'Ship') -> None:
    """glTF 2.0 (``.glb`` binary or ``.gltf`` + embedded buffer): the mesh on one node with
    a LINEAR translation + rotation animation, sampled at every frame time (s from 0)."""
    try:  # pygltflib is optional (the export extra)
        import pygltflib as g
    except ImportError:
        raise ShipSimError("export --format gltf needs pygltflib (pip install 'pygltflib').")
    if transforms.up != 'y':
        raise ShipSimError('export --format gltf expects --up y (glTF is y-up by definition).')
    points = mesh_points(vertices, 'y').astype(np.float32)
    indices = np.asarray(faces, dtype=np.uint32).ravel()
    times = (transforms.time - transforms.time[0]).astype(np.float32)
    translation = transforms.translation.astype(np.float32)
    rotation = transforms.quaternions().astype(np.float32)  # glTF order x, y, z, w
    chunks = [points.tobytes(), indices.tobytes(), times.tobytes(), translation.tobytes(),
              rotation.tobytes()]
    offsets = np.concatenate([[0], np.cumsum([len(c) for c in chunks])]).tolist()
    blob = b''.join(chunks)
    views = [g.BufferView(buffer=0, byteOffset=offsets[i], byteLength=len(chunks[i]),
                          target=(g.ARRAY_BUFFER if i == 0 else
                                  g.ELEMENT_ARRAY_BUFFER if i == 1 else None))
             for i in range(len(chunks))]
    accessors = [
        g.Accessor(bufferView=0, componentType=g.FLOAT, count=len(points), type=g.VEC3,
                   min=points.min(axis=0).tolist(), max=points.max(axis=0).tolist()),
        g.Accessor(bufferView=1, componentType=g.UNSIGNED_INT, count=len(indices),
                   type=g.SCALAR),
        g.Accessor(bufferView=2, componentType=g.FLOAT, count=len(times), type=g.SCALAR,
                   min=[float(times.min())], max=[float(times.max())]),
        g.Accessor(bufferView=3, componentType=g.FLOAT, count=len(times), type=g.VEC3),
        g.Accessor(bufferView=4, componentType=g.FLOAT, count=len(times), type=g.VEC4),
    ]
    gltf = g.GLTF2(
        asset=g.Asset(version='2.0', generator='ship_sim export'),
        scene=0, scenes=[g.Scene(nodes=[0])],
        nodes=[g.Node(name=name, mesh=0, translation=translation[0].tolist(),
                      rotation=rotation[0].tolist())],
        meshes=[g.Mesh(name=f'{name}Hull', primitives=[g.Primitive(
            attributes=g.Attributes(POSITION=0), indices=1, mode=g.TRIANGLES)])],
        animations=[g.Animation(name='simulation', samplers=[
            g.AnimationSampler(input=2, output=3, interpolation=g.ANIM_LINEAR),
            g.AnimationSampler(input=2, output=4, interpolation=g.ANIM_LINEAR)], channels=[
            g.AnimationChannel(sampler=0, target=g.AnimationChannelTarget(
                node=0, path='translation')),
            g.AnimationChannel(sampler=1, target=g.AnimationChannelTarget(
                node=0, path='rotation'))])],
        accessors=accessors, bufferViews=views, buffers=[g.Buffer(byteLength=len(blob))])
    gltf.set_binary_blob(blob)
    if path.lower().endswith('.gltf'):
        gltf.convert_buffers(g.BufferFormat.DATAURI)
        gltf.save_json(path)
    else:
        gltf.save_binary(path)


def export_run(run_dir: str, fmt: str, out: str, up: str = '', start_frame: int = 1,
               ocean_cells: int = 0, ocean_margin: float = 0.0) -> str:
    """Export a run directory (trajectory.csv + params.yaml) to ``out``; return the path.

    ``ocean_cells`` > 0 adds the animated ocean surface (USD only): a grid of that many cells
    per side over the track plus ``ocean_margin`` m (default: the hull's length).
    """
    if fmt not in FORMATS:
        raise ShipSimError(f"export --format expects one of {', '.join(FORMATS)}, got '{fmt}'.")
    if ocean_cells and fmt != 'usd':
        raise ShipSimError('export --ocean expects --format usd (the other formats carry '
                           'transforms only).')
    if not ocean_margin >= 0:
        raise ShipSimError(f'export --ocean-margin expects metres >= 0, got {ocean_margin:g}.')
    if ocean_cells < 0 or ocean_cells > 1024:
        raise ShipSimError(f'export --ocean expects 1 to 1024 cells per side, got {ocean_cells}.')
    if fmt == 'usd' and os.path.splitext(out)[1].lower() not in USD_EXTENSIONS:
        raise ShipSimError(f"export --out '{out}' expects a {', '.join(USD_EXTENSIONS)} file "
                           'for --format usd.')
    trajectory, config, hull = load_run(run_dir)
    if hull is None:
        raise ShipSimError(f"run '{run_dir}': its hull (params.yaml ship.*) cannot be loaded.")
    up = up or DEFAULT_UP[fmt]
    transforms = run_transforms(trajectory, hull.center_of_mass, up, start_frame)
    parent = os.path.dirname(os.path.abspath(out))
    os.makedirs(parent, exist_ok=True)
    if fmt == 'chan':
        write_chan(transforms, out)
    elif fmt == 'csv':
        write_csv(transforms, trajectory, out)
    elif fmt == 'usd':
        ocean = None
        if ocean_cells > 0:
            margin = ocean_margin or float(np.ptp(hull.render_vertices, axis=0).max())
            ocean = ocean_patch(trajectory, OceanSurface(config), ocean_cells, margin)
        write_usd(transforms, hull.render_vertices, hull.render_faces, out,
                  float(config['solver.frame_rate']), ocean=ocean)
    else:
        write_gltf(transforms, hull.render_vertices, hull.render_faces, out)
    return out


def describe(fmt: str, up: str) -> str:
    """One line saying what a user gets (for the CLI)."""
    return {'usd': 'USD stage (mesh under an animated xform)',
            'chan': '.chan (frame tx ty tz rx ry rz, degrees, rotation order xyz)',
            'csv': 'CSV (translation + rotation vector per frame)',
            'gltf': 'glTF (node translation/rotation animation)'}[fmt] + f', {up} up'
