"""Keys every N frames: which frames get keys, and how far the keyed motion strays between them.

A bake samples the exact motion at every frame; with a step of N it keys frames
``start, start + N, ...`` and always the last one, and Blender's interpolation fills
the frames between.  The error is measured where it matters, at the frames without keys.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

from ..errors import InvalidParameterError
from ..rotations.quaternion import angle_between


def key_indices(count: int, step: int) -> NDArray[np.intp]:
    """Indices of the samples that get keys: every ``step``-th from the first, and the last.

    Parameters
    ----------
    count : int
        Samples (frames) baked, at least 1.
    step : int
        At least 1.

    Returns
    -------
    ndarray of int, shape (K,)
        Increasing, starting at 0 and ending at ``count - 1``.
    """
    if isinstance(step, bool) or not isinstance(step, (int, np.integer)) or step < 1:
        raise InvalidParameterError(f"`step` must be a whole number of at least 1, got {step!r}.", "step")
    if count < 1:
        raise InvalidParameterError(f"There must be at least one frame to key, got {count}.", "frames")
    keyed = np.arange(0, count, int(step))
    return keyed if keyed[-1] == count - 1 else np.append(keyed, count - 1)


def errors_between_keys(
    exact_positions: ArrayLike, keyed_positions: ArrayLike, exact_rotations: ArrayLike, keyed_rotations: ArrayLike
) -> tuple[float, float]:
    """The largest distance and angle between the exact motion and the keyed one.

    Parameters
    ----------
    exact_positions, keyed_positions : array_like, shape (F, 3)
        The exact positions and the keyed curves evaluated at the same frames.
    exact_rotations, keyed_rotations : array_like, shape (F, 4)
        Rotations as quaternions (w, x, y, z); not necessarily of unit length (keyed
        quaternions are interpolated per component).

    Returns
    -------
    distance : float
        Largest distance, in the units of the positions.
    angle : float
        Largest rotation angle between the two, degrees.
    """
    p = np.asarray(exact_positions, dtype=np.float64)
    q = np.asarray(keyed_positions, dtype=np.float64)
    a = np.asarray(exact_rotations, dtype=np.float64)
    b = np.asarray(keyed_rotations, dtype=np.float64)
    if p.shape != q.shape or p.ndim != 2 or p.shape[1] != 3 or a.shape != b.shape or a.shape != (len(p), 4):
        raise InvalidParameterError(
            f"Positions must be (F, 3) and rotations (F, 4) for the same F, got {p.shape}, {q.shape}, {a.shape}, {b.shape}.",
            "positions",
        )
    if not len(p):
        return 0.0, 0.0
    distance = float(np.linalg.norm(p - q, axis=1).max())
    unit_a = a / np.linalg.norm(a, axis=1, keepdims=True)
    unit_b = b / np.linalg.norm(b, axis=1, keepdims=True)
    return distance, float(np.degrees(angle_between(unit_a, unit_b)).max())
