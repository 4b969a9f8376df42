"""From world-space motion to an object's own location and rotation channels.

Blender composes ``matrix_world = parent_space @ matrix_basis`` (before the object's
constraints), where ``parent_space`` is ``parent.matrix_world @ matrix_parent_inverse``
for an object parent, and the basis applies ``location + delta_location`` and the
rotation ``delta_rotation @ rotation``.  Solving for the channels gives the local
values Pathglide writes, so a parented, delta-transformed object still lands on the
world-space path.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError


@dataclasses.dataclass
class LocalMotion:
    """Channel values, one row per frame.

    Attributes
    ----------
    locations : ndarray, shape (F, 3)
        Values for the ``location`` channels.
    rotations : ndarray, shape (F, 3, 3)
        Rotation for the rotation channels (before conversion to quaternion or Euler).
    skewed : bool
        True when the parent space is not a rotation times a uniform scale, so no
        rotation of the object can keep its world orientation exactly (the closest
        rotation is used).
    """

    locations: NDArray[np.float64]
    rotations: NDArray[np.float64]
    skewed: bool


def nearest_rotation(matrix: ArrayLike) -> NDArray[np.float64]:
    """Closest rotation to each matrix (polar decomposition by SVD).

    Parameters
    ----------
    matrix : array_like, shape (..., 3, 3)
        Non-singular matrices.

    Returns
    -------
    ndarray, shape (..., 3, 3)
        Orthonormal, determinant +1.
    """
    m = np.asarray(matrix, dtype=np.float64)
    u, _, vt = np.linalg.svd(m)
    flip = np.linalg.det(u @ vt) < 0
    if np.any(flip):
        u = u.copy()
        u[flip, :, -1] *= -1.0
    return u @ vt


def world_to_local(
    positions: ArrayLike,
    rotations: ArrayLike,
    parent_space: ArrayLike | None = None,
    delta_location: ArrayLike = (0.0, 0.0, 0.0),
    delta_rotation: ArrayLike | None = None,
) -> LocalMotion:
    """Local channel values that reproduce world positions and orientations.

    Parameters
    ----------
    positions : array_like, shape (F, 3)
        World positions.
    rotations : array_like, shape (F, 3, 3)
        World orientations.
    parent_space : array_like, shape (4, 4) or (F, 4, 4), optional
        Matrix of the object's parent space (identity when the object has no parent).
    delta_location : array_like, shape (3,)
    delta_rotation : array_like, shape (3, 3), optional
        The object's delta rotation as a matrix.

    Returns
    -------
    LocalMotion

    Raises
    ------
    InvalidParameterError
        A singular parent space (a parent scaled to zero).
    """
    loc = np.asarray(positions, dtype=np.float64)
    rot = np.asarray(rotations, dtype=np.float64)
    skewed = False
    if parent_space is not None and not np.allclose(parent_space, np.eye(4), rtol=0.0, atol=1e-12):
        pe = np.broadcast_to(np.asarray(parent_space, dtype=np.float64), (len(loc), 4, 4))
        try:
            inv = np.linalg.inv(pe)
        except np.linalg.LinAlgError:
            raise InvalidParameterError(
                "The parent space is singular (a parent scaled to zero); the object has no local transform.",
                "parent_space",
            ) from None
        loc = np.einsum("fij,fj->fi", inv[:, :3, :3], loc) + inv[:, :3, 3]
        lin = inv[:, :3, :3] @ rot
        # Under a uniformly scaled parent `lin` is a scaled rotation: lin^T lin = c I.
        gram = np.swapaxes(lin, -1, -2) @ lin
        scale2 = np.trace(gram, axis1=-2, axis2=-1)[:, None, None] / 3.0
        skewed = bool(np.abs(gram - scale2 * np.eye(3)).max() > 1e-6 * scale2.max())
        rot = nearest_rotation(lin)
    dloc = np.asarray(delta_location, dtype=np.float64)
    if dloc.any():
        loc = loc - dloc
    if delta_rotation is not None:
        d = np.asarray(delta_rotation, dtype=np.float64)
        if not np.allclose(d, np.eye(3), rtol=0.0, atol=0.0):
            rot = d.T @ rot
    return LocalMotion(loc, rot, skewed)
