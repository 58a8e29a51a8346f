"""Cross-parameter checks: constraints no single parameter's range can express.

Each check takes the full values mapping (every parameter, already coerced) and returns
``None`` or one sentence; :class:`~ship_sim.config.Config` runs every entry of :data:`CHECKS`
in order and refuses with the first sentence.  The list is explicit and complete: a new
constraint is a function here and an entry in :data:`CHECKS`.
"""
from __future__ import annotations

import math
from typing import Any, Callable, Mapping, Optional

from ship_sim.errors import ParameterError
from ship_sim.io.sea_view import MAX_VERTICES_PER_SIDE, vertices_per_side
from ship_sim.ocean.spectra import peak_wavelength, regular_grid_check, spectrum_from_config
from ship_sim.ocean.spreading import spreading_from_config

#: The patch must hold this many peak wavelengths, and a peak wavelength this many cells.
MIN_PEAK_WAVELENGTHS_PER_PATCH = 2.0
MIN_CELLS_PER_PEAK_WAVELENGTH = 4.0


def check_trajectory(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse keyframe positions that are not x y z per keyframe time, or unordered times."""
    times = values['pid.trajectory_times']
    positions = values['pid.trajectory_positions']
    if len(positions) != 3 * len(times):
        return ("parameter 'pid.trajectory_positions' expects 3 numbers (x y z) per entry of "
                f"'pid.trajectory_times' ({3 * len(times)}), got {len(positions)}.")
    if any(b <= a for a, b in zip(times, times[1:])):
        return "parameter 'pid.trajectory_times' expects strictly increasing times."
    return None


def check_grid_size(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse an FFT grid whose side is not a power of two."""
    n = values['ocean.grid_size']
    if n & (n - 1):
        return f"parameter 'ocean.grid_size' expects a power of two, got {n}."
    return None


def check_box_size(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse a builtin:box too large or too slender to float and to triangulate."""
    # a needle or a sheet has no 3-D hull to float, and its even triangulation would need
    # billions of triangles (a 1e20 x 1 x 1 box asked for 1.4 TiB)
    if values['ship.mesh'] != 'builtin:box':
        return None
    sides = values['ship.box_size']
    if max(sides) > 1.0e5 or max(sides) > 1.0e3 * min(sides):
        return ("parameter 'ship.box_size' expects sides of at most 1e5 m within a factor "
                f"1000 of each other, got [{', '.join(f'{s:g}' for s in sides)}].")
    return None


def check_ochi_parameters(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse Ochi-Hubble parameters that are neither empty nor six numbers."""
    ochi = values['ocean.ochi_parameters']
    if len(ochi) not in (0, 6):
        return ("parameter 'ocean.ochi_parameters' expects 6 numbers "
                f'[Hs1, Hs2, wm1, wm2, lambda1, lambda2] or none, got {len(ochi)}.')
    return None


def check_patch_size(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse a sea the ocean cannot build, a patch too small or a grid too coarse for its peak.

    The spectrum and the spreading are built from ``values`` (their refusals become this
    check's sentence); a non-flat sea needs :data:`MIN_PEAK_WAVELENGTHS_PER_PATCH` peak
    wavelengths per patch and :data:`MIN_CELLS_PER_PEAK_WAVELENGTH` cells per peak wavelength.
    """
    if values['ocean.spectrum'] == 'flat':
        return None
    if values['ocean.spectrum'] == 'regular':  # whole wavelengths per patch, each resolved
        return regular_grid_check(values)
    try:
        spectrum = spectrum_from_config(values)
        spreading_from_config(values, spectrum)
    except ParameterError as error:
        return str(error)
    lam = peak_wavelength(values, spectrum)
    if not math.isfinite(lam):
        return None
    size, n = values['ocean.patch_size'], values['ocean.grid_size']
    if size < MIN_PEAK_WAVELENGTHS_PER_PATCH * lam:
        return (f"parameter 'ocean.patch_size' expects at least "
                f'{MIN_PEAK_WAVELENGTHS_PER_PATCH:g} peak wavelengths '
                f'({MIN_PEAK_WAVELENGTHS_PER_PATCH * lam:.4g} m) for this spectrum, '
                f'got {size:g} m.')
    if size / n > lam / MIN_CELLS_PER_PEAK_WAVELENGTH:
        need = int(2 ** math.ceil(math.log2(MIN_CELLS_PER_PEAK_WAVELENGTH * size / lam)))
        return (f"parameter 'ocean.grid_size' expects at least {need} cells over "
                f"'ocean.patch_size' {size:g} m to resolve the {lam:.4g} m peak wavelength "
                f'({MIN_CELLS_PER_PEAK_WAVELENGTH:g} cells per wavelength), got {n}.')
    return None


def check_gps_datum(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse a GNSS datum whose latitude or longitude is off the globe."""
    latitude, longitude, _ = values['gps.datum']
    if not -90.0 <= latitude <= 90.0:
        return ("parameter 'gps.datum' expects a latitude within [-90, 90] degrees, got "
                f'{latitude:g}.')
    if not -180.0 <= longitude <= 180.0:
        return ("parameter 'gps.datum' expects a longitude within [-180, 180] degrees, got "
                f'{longitude:g}.')
    return None


def check_sensor_rates(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse an enabled sensor sampling faster than the frames it samples."""
    # one reading per frame at most: the noise sigma = density * sqrt(rate) assumes the rate
    for sensor in ('imu', 'gps'):
        rate, frame_rate = values[f'{sensor}.rate'], values['solver.frame_rate']
        if values[f'{sensor}.enabled'] and rate > frame_rate:
            return (f"parameter '{sensor}.rate' expects at most solver.frame_rate "
                    f'({frame_rate:g} Hz), got {rate:g} Hz.')
    return None


def check_frame_names(values: Mapping[str, Any]) -> Optional[str]:
    """REP 105 frame names: valid ROS frame ids, five different ones (ship_sim/ros/frames.py,
    which imports no rclpy)."""
    from ship_sim.ros.frames import frame_name_problem
    return frame_name_problem(values)


def check_sea_view(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse a drawn sea window of more vertices per side than a viewer message can carry."""
    cell = values['ocean.patch_size'] / values['ocean.grid_size']
    side = vertices_per_side(values['sea_view.size'], values['sea_view.resolution'], cell)
    if side > MAX_VERTICES_PER_SIDE:
        return (f"parameters 'sea_view.size' and 'sea_view.resolution' expect at most "
                f'{MAX_VERTICES_PER_SIDE} vertices per side, got {side} '
                f"(size {values['sea_view.size']:g} m at {cell:g} m cells); draw a smaller "
                'sea or a coarser one.')
    return None


def check_vessel_actuators(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse an actuator list that does not parse (fields, types, ranges; the mount points
    are checked against the hull's bounding box when the hull is built)."""
    from ship_sim.vessel.actuators import parse_actuators
    if not values['vessel.actuators'].strip():
        return None
    try:
        parse_actuators(values['vessel.actuators'])
    except ParameterError as error:
        return str(error)
    return None


def check_resistance_curve(values: Mapping[str, Any]) -> Optional[str]:
    """Refuse a user resistance curve that is not increasing with speed."""
    from ship_sim.vessel.resistance import check_curve
    speeds = values['vessel.resistance_curve_speeds']
    forces = values['vessel.resistance_curve_forces']
    if not (len(speeds) or len(forces)):
        return None
    try:
        check_curve(speeds, forces)
    except ParameterError as error:
        return str(error)
    return None


Check = Callable[[Mapping[str, Any]], Optional[str]]

#: Every cross-parameter check, in the order they run.  The grid and Ochi checks come before
#: the patch check, which builds the spectrum from those parameters.
CHECKS: tuple[Check, ...] = (
    check_trajectory,
    check_grid_size,
    check_box_size,
    check_ochi_parameters,
    check_patch_size,
    check_gps_datum,
    check_sensor_rates,
    check_vessel_actuators,
    check_resistance_curve,
    check_sea_view,
    check_frame_names,
)
