"""Following a path that moves: world-space inputs taken into the path's own space.

A path carried by a moving object (a rail on a ship, a curve parented to a turning
platform) is followed in its own space: the timing runs along the path as it is
drawn, and each sample's position and rotation are mapped to world by the path's
transform at that sample, ``world = M_f @ p``.  The orientation is worked out in that
space too, so that everything the path itself defines -- its tangent, its Frenet and
rotation-minimising frames, its tilt, the points ahead on it, the curvature banking
uses -- turns with it, while what is given in world space means the same as on a
still path: a look-at point or object, a centre of interest travelling another curve,
an up direction (world +Z by default), an up object or curve, orientation keys.
Those are taken into the path's space at each sample first
(:func:`inputs_in_space`), which is exact because the motion is rigid: a rotation
maps the world tangent, up and view of a sample to the path's own and back.

Only rigid motions are followed (:func:`rigid_motion`): rotation and translation,
``M_f = [R_f | t_f]`` with ``R_f`` a rotation.  A motion that scales the path (its
length would change from frame to frame, so "distance along the path" would mean a
different distance at each frame), stretches it unevenly or mirrors it is refused,
naming the sample.  A still, uneven scale of the path itself is not part of the
motion: the caller hands over the path as it is at one frame and the motion from
there (``M_f = W_f W_0^-1`` of the path's world matrices), which is rigid when only
the transforms above the scale move.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..checks import real_array
from ..errors import InvalidParameterError
from ..rotations.matrices import nearest_rotations
from .inputs import OrientationInputs, checked_vectors
from .targets import points_at_fraction

Array = NDArray[np.float64]

#: A motion's linear part is rigid when its singular values are within this of 1
#: (relative): Blender's matrices are single precision, so a turning parent's product
#: is orthonormal to about 1e-7, and a real scale of 1.00001 is still refused.
RIGID_TOLERANCE = 1e-5

__all__ = ["RIGID_TOLERANCE", "inputs_in_space", "non_rigid", "rigid_motion", "space_rotations"]


def non_rigid(matrices: ArrayLike, name: str = "space") -> tuple[int, str] | None:
    """The first of F transforms that is not a rotation plus a translation, and why.

    Parameters
    ----------
    matrices : array_like, shape (F, 4, 4)
        Affine transforms acting on column vectors.
    name : str
        The argument's name, for the message of a malformed array.

    Returns
    -------
    (int, str) or None
        The index of the first transform that is not rigid within
        :data:`RIGID_TOLERANCE`, and what it does instead (``"scales it by 1.5"``,
        ``"stretches it unevenly (by 0.5 to 2)"``, ``"mirrors it"``, ``"is not an
        affine transform"``); ``None`` when all are rigid.

    Raises
    ------
    InvalidParameterError
        ``matrices`` not finite numbers of shape (F, 4, 4).
    """
    m = real_array(matrices, name, (4, 4), "(F, 4, 4)", ndim=3)
    bottom = np.abs(m[:, 3, :] - np.array([0.0, 0.0, 0.0, 1.0])).max(axis=1) if len(m) else np.zeros(0)
    sigma = np.linalg.svd(m[:, :3, :3], compute_uv=False) if len(m) else np.zeros((0, 3))
    det = np.linalg.det(m[:, :3, :3]) if len(m) else np.zeros(0)
    bad = (bottom > RIGID_TOLERANCE) | (np.abs(sigma - 1.0).max(axis=1, initial=0.0) > RIGID_TOLERANCE) | ~(det > 0)
    if not bad.any():
        return None
    i = int(np.flatnonzero(bad)[0])
    s = sigma[i]
    if bottom[i] > RIGID_TOLERANCE:
        what = "is not an affine transform (its last row is not 0, 0, 0, 1)"
    elif not det[i] > 0:
        what = "mirrors it" if det[i] < 0 else "flattens it to nothing (a zero scale)"
    elif s[0] - s[2] <= RIGID_TOLERANCE * s[0]:
        what = f"scales it by {float(s.mean()):.6g}"
    else:
        what = f"stretches it unevenly (by {float(s[2]):.6g} to {float(s[0]):.6g})"
    return i, what


def rigid_motion(matrices: ArrayLike, name: str = "space") -> tuple[Array, Array]:
    """F rigid transforms, checked, and their rotations.

    Parameters
    ----------
    matrices : array_like, shape (F, 4, 4)
        ``[R_f | t_f]`` acting on column vectors; ``R_f`` orthonormal within
        :data:`RIGID_TOLERANCE` (single-precision matrices pass).

    Returns
    -------
    matrices : ndarray, shape (F, 4, 4)
        As given, in float64 (positions are mapped by these exactly).
    rotations : ndarray, shape (F, 3, 3)
        The nearest rotation to each ``R_f`` (orthonormal to rounding), which maps
        directions and orientations.

    Raises
    ------
    InvalidParameterError
        Naming ``name`` and the sample: not finite (F, 4, 4) numbers (F >= 1), or a
        transform that scales, stretches or mirrors (:func:`non_rigid`).
    """
    m = real_array(matrices, name, (4, 4), "(F, 4, 4)", ndim=3)
    if not len(m):
        raise InvalidParameterError(f"`{name}` must have one transform per sample, shape (F, 4, 4) with F >= 1.", name)
    found = non_rigid(m, name)
    if found is not None:
        i, what = found
        raise InvalidParameterError(
            f"`{name}` at sample {i} {what}; a moving path is followed when it only turns and moves "
            "(rotation and translation), so that its length is the same at every frame.",
            name,
        )
    return m, nearest_rotations(m[:, :3, :3], name)


def inputs_in_space(inputs: OrientationInputs, fraction: Array, world_up: ArrayLike) -> OrientationInputs:
    """World-space orientation inputs in the moving space ``inputs.space``, per sample.

    Parameters
    ----------
    inputs : OrientationInputs
        With ``space`` (F, 4, 4) set: the path's space at each sample.
    fraction : ndarray, shape (F,)
        Each sample's fraction of the path length (where a look-at or up curve is
        read: ``C(s)`` and ``U(s)`` stay world-space curves).
    world_up : array_like, shape (3,)
        The world up used when ``inputs`` gives no up.

    Returns
    -------
    OrientationInputs
        ``look_at`` and ``up_points`` as points (F, 3) and ``up`` as directions
        (F, 3) in the path's space (the curves ``look_at_path`` and ``up_path`` read
        at ``fraction`` and taken in as points); ``tilt`` and ``space`` unchanged
        (``space`` still maps orientation keys, which are world rotations, in
        :func:`.keys.keys_finish`).

    Raises
    ------
    InvalidParameterError
        ``inputs`` without ``space``; ``fraction`` not (F,); an input of the wrong shape.
    """
    if not isinstance(inputs, OrientationInputs) or inputs.space is None:
        raise InvalidParameterError("`inputs` must be OrientationInputs with a `space`.", "inputs")
    space, rotations = rigid_motion(inputs.space, "space")
    count = len(space)
    fraction = real_array(fraction, "fraction", (), f"({count},)", ndim=1)
    if len(fraction) != count:
        raise InvalidParameterError(f"`fraction` has {len(fraction)} samples; `space` has {count}.", "fraction")
    inverse = np.linalg.inv(space)
    up_arg = real_array(world_up, "world_up", (3,), "(3,)", ndim=1)

    def points_in(value: Array, name: str) -> Array:
        p = np.broadcast_to(checked_vectors(value, count, name), (count, 3))
        return np.einsum("fij,fj->fi", inverse[:, :3, :3], p) + inverse[:, :3, 3]

    def directions_in(value: Array, name: str) -> Array:
        d = np.broadcast_to(checked_vectors(value, count, name), (count, 3))
        return np.einsum("fji,fj->fi", rotations, d)  # Rᵀ d

    look_at = inputs.look_at
    if inputs.look_at_path is not None:
        look_at = points_at_fraction(inputs.look_at_path, fraction)
    up_points = inputs.up_points
    if inputs.up_path is not None:
        up_points = points_at_fraction(inputs.up_path, fraction)
    changes: dict[str, object] = {"look_at_path": None, "up_path": None, "look_at": None, "up_points": None, "up": None}
    if look_at is not None:
        changes["look_at"] = points_in(look_at, "look_at")
    if up_points is not None:
        changes["up_points"] = points_in(up_points, "up")
    elif inputs.up is not None:
        changes["up"] = directions_in(inputs.up, "up")
    else:
        changes["up"] = directions_in(up_arg, "world_up")
    return dataclasses.replace(inputs, **changes)  # type: ignore[arg-type]


def space_rotations(inputs: OrientationInputs) -> Array | None:
    """The rotations (F, 3, 3) of ``inputs.space``, or ``None`` for world space."""
    return None if inputs.space is None else rigid_motion(inputs.space, "space")[1]
