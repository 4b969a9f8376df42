"""What an orientation needs from the scene, resolved to numbers and checked.

The front ends resolve objects and curves (a look-at target, an up object, the path
curve's tilt) into :class:`OrientationInputs`; :func:`up_reference` turns its up
into one direction per sample.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..arclength import ArcLength
from ..checks import real_array
from ..errors import InvalidParameterError
from .targets import points_at_fraction

Array = NDArray[np.float64]


@dataclasses.dataclass
class OrientationInputs:
    """What an orientation needs from the scene, resolved to numbers.

    Attributes
    ----------
    look_at : ndarray, shape (3,) or (F, 3), optional
        Centre of interest for ``look-at``: a point, or one per frame (a moving
        object).
    look_at_path : ArcLength, optional
        With ``along=true``: the curve the centre of interest travels, ``C(s)``, at
        the object's fraction of its own path.
    up : ndarray, shape (3,) or (F, 3), optional
        Up reference direction (world +Z when nothing is given), or one per frame
        (an object's axis).
    up_points : ndarray, shape (3,) or (F, 3), optional
        An up function ``U(s)`` as points: up is ``U(s) - P(s)`` (the lecture's
        ``u = w × (U(s) − P(s))``).
    up_path : ArcLength, optional
        ``U(s)`` as a curve, at the object's fraction of its own path.
    tilt : ndarray, shape (m + 1,), optional
        The path curve's tilt (radians) at its joints ``u = 0 .. m``, interpolated
        linearly in ``u`` as Blender's default tilt interpolation does.
    space : ndarray, shape (F, 4, 4), optional
        A path that moves: its rigid transform at each sample, from the space the
        path, its table and the positions are given in to world.  Every other input
        stays in world space: :func:`.orient.orient` takes them into the path's
        space at each sample (:mod:`.space`), and the rotations it returns are in
        the path's space too (``world = R_f @ rotation``).
    """

    look_at: Array | None = None
    look_at_path: ArcLength | None = None
    up: Array | None = None
    up_points: Array | None = None
    up_path: ArcLength | None = None
    tilt: Array | None = None
    space: Array | None = None

    def __post_init__(self) -> None:
        for name in ("look_at", "up", "up_points"):
            value = getattr(self, name)
            if value is not None:
                a = real_array(value, name, finite=False)
                finite = bool(np.isfinite(a).all())
                if a.ndim not in (1, 2) or a.shape[-1] != 3 or not finite:
                    raise InvalidParameterError(
                        f"`{name}` must be a finite point or direction, shape (3,) or (F, 3), got shape {a.shape}"
                        + ("" if finite else " with non-finite values") + ".",
                        name,
                    )
                setattr(self, name, a)
        if self.tilt is not None:
            self.tilt = real_array(self.tilt, "tilt", (), "(m + 1,)", ndim=1)
        if self.space is not None:  # rigid or not: judged where it is used (.space.rigid_motion)
            self.space = real_array(self.space, "space", (4, 4), "(F, 4, 4)", ndim=3)
        for name in ("look_at_path", "up_path"):
            value = getattr(self, name)
            if value is not None and not isinstance(value, ArcLength):
                raise InvalidParameterError(
                    f"`{name}` must be an ArcLength (the curve's table), got {type(value).__name__}.", name
                )


def checked_vectors(value: ArrayLike, count: int, name: str) -> Array:
    """``value`` as one point or direction, shape (3,), or one per sample, (count, 3).

    Raises
    ------
    InvalidParameterError
        Another shape, or non-finite values; the message names ``name``.
    """
    a = real_array(value, name, finite=False)
    if a.shape not in ((3,), (count, 3)) or not np.isfinite(a).all():
        raise InvalidParameterError(
            f"`{name}` must be a finite point or direction, shape (3,) or ({count}, 3), got shape {a.shape}"
            + ("" if np.isfinite(a).all() else " with non-finite values") + ".",
            name,
        )
    return a


def up_reference(inputs: OrientationInputs, positions: Array, fraction: Array, world_up: Array) -> Array:
    """The up reference at F samples: ``U(s) - P(s)``, an up direction, or world up.

    Parameters
    ----------
    inputs : OrientationInputs
        ``up_path`` wins over ``up_points``, which wins over ``up``.
    positions : ndarray, shape (F, 3)
        ``P(s)`` at the samples.
    fraction : ndarray, shape (F,)
        Each sample's fraction of the path length (where ``up_path`` is read).
    world_up : ndarray, shape (3,)
        Up when ``inputs`` gives none.

    Returns
    -------
    ndarray, shape (3,) or (F, 3)

    Raises
    ------
    InvalidParameterError
        An up of the wrong shape, non-finite or zero.
    """
    count = len(positions)
    if inputs.up_path is not None:
        return points_at_fraction(inputs.up_path, fraction) - positions
    if inputs.up_points is not None:
        return checked_vectors(inputs.up_points, count, "up") - positions
    if inputs.up is not None:
        up = checked_vectors(inputs.up, count, "up")
        if not (np.linalg.norm(up, axis=-1) > 0).all():
            raise InvalidParameterError("`up` must be a non-zero direction.", "up")
        return up
    return world_up
