"""Latitude and longitude to a local frame in metres: x east, y north, z up.

The horizontal coordinates are the east and north coordinates of the point in the plane
tangent to the WGS 84 ellipsoid at the origin (through geodetic → Earth-centred →
east-north-up, exactly): an orthographic projection of the ellipsoid onto that plane.
Distances in it are shorter than on the ground by a factor ``cos(d / R)``: 1.2e-6 (1 cm
in 10 km) at 10 km from the origin, 3e-5 at 50 km -- far below a GPS receiver's error
for any track an animation follows.  ``z`` is the elevation above the origin's, as
recorded (not the drop of the ground below the tangent plane, which would be 8 m at
10 km), so a flat lake shore stays flat.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError

#: WGS 84: semi-major axis (m) and flattening.
A = 6378137.0
F = 1.0 / 298.257223563
E2 = F * (2.0 - F)

Array = NDArray[np.float64]


def ecef(latitude: ArrayLike, longitude: ArrayLike, height: ArrayLike = 0.0) -> Array:
    """Earth-centred, Earth-fixed coordinates (m) of geodetic points, shape (..., 3)."""
    lat, lon = np.radians(np.asarray(latitude, dtype=np.float64)), np.radians(np.asarray(longitude, dtype=np.float64))
    h = np.asarray(height, dtype=np.float64)
    n = A / np.sqrt(1.0 - E2 * np.sin(lat) ** 2)  # prime vertical radius of curvature
    return np.stack([
        (n + h) * np.cos(lat) * np.cos(lon),
        (n + h) * np.cos(lat) * np.sin(lon),
        (n * (1.0 - E2) + h) * np.sin(lat),
    ], axis=-1)


def local_metres(
    latitude: ArrayLike, longitude: ArrayLike, elevation: ArrayLike, origin: tuple[float, float, float] | None = None
) -> Array:
    """Points (n, 3) in metres: x east, y north (tangent plane at ``origin``), z elevation above it.

    Parameters
    ----------
    latitude, longitude : array_like, shape (n,)
        Degrees (WGS 84).
    elevation : array_like, shape (n,)
        Metres; NaN where unknown (taken as the origin's).
    origin : (lat, lon, elevation), optional
        Where the world origin is; the first point by default.
    """
    lat = np.asarray(latitude, dtype=np.float64)
    lon = np.asarray(longitude, dtype=np.float64)
    ele = np.asarray(elevation, dtype=np.float64)
    if not (lat.shape == lon.shape == ele.shape and lat.ndim == 1 and len(lat)):
        raise InvalidParameterError("`latitude`, `longitude` and `elevation` must be 1-D arrays of one length.", "latitude")
    if origin is None:
        known = np.flatnonzero(np.isfinite(ele))
        origin = (float(lat[0]), float(lon[0]), float(ele[known[0]]) if known.size else 0.0)
    lat0, lon0, h0 = origin
    # Horizontal: east and north in the tangent plane (the ground's, at height 0).
    d = ecef(lat, lon) - ecef(lat0, lon0)
    phi, lam = np.radians(lat0), np.radians(lon0)
    east = np.array([-np.sin(lam), np.cos(lam), 0.0])
    north = np.array([-np.sin(phi) * np.cos(lam), -np.sin(phi) * np.sin(lam), np.cos(phi)])
    z = np.where(np.isfinite(ele), ele, h0) - h0
    return np.column_stack([d @ east, d @ north, z])
