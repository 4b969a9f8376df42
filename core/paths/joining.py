"""Joining paths end to start (a curve's splines followed one after another)."""

from __future__ import annotations

import numpy as np

from ..checks import real_number
from ..errors import InvalidParameterError, PathError
from .bezier import BezierPath
from .path import CompositePath, Path, path_list


def bridged(parts: list[BezierPath]) -> BezierPath:
    """Open Bézier paths one after another as one, the end of each joined to the start of
    the next by a straight segment (none where they already meet).

    Parameters
    ----------
    parts : list of BezierPath
        At least one.

    Raises
    ------
    PathError
        ``parts`` empty or holding something that is not a :class:`~.bezier.BezierPath`.
    """
    parts = path_list(parts, "parts")  # type: ignore[assignment]
    if not all(isinstance(p, BezierPath) for p in parts):
        raise PathError("`parts` must be Bézier paths (BezierPath).", "parts")
    control = [parts[0].control]
    for prev, part in zip(parts, parts[1:]):
        a, b = prev.control[-1, 3], part.control[0, 0]
        if not np.array_equal(a, b):
            control.append(BezierPath.from_polyline(np.array([a, b])).control)
        control.append(part.control)
    return BezierPath(np.concatenate(control))


def join_paths(parts: list[Path], tolerance: float = 1e-6) -> tuple[Path, list[tuple[int, float]]]:
    """Join paths end to start; a gap wider than ``tolerance`` (relative to the
    size of the whole) is bridged by a straight segment and reported.

    Parameters
    ----------
    parts : list of Path
        At least one.
    tolerance : float
        Relative to the size of the whole, at least 0.

    Returns
    -------
    path : Path
        The one part itself, or a :class:`~.path.CompositePath`.
    gaps : list of (int, float)
        ``(k, distance)``: the end of part ``k`` was this far from the start of
        part ``k + 1`` and a bridge was inserted.

    Raises
    ------
    PathError
        ``parts`` empty or holding something that is not a path.
    InvalidParameterError
        ``tolerance`` not a number >= 0.
    """
    parts = path_list(parts, "parts")
    tolerance = real_number(tolerance, "tolerance")
    if tolerance < 0:
        raise InvalidParameterError(f"`tolerance` must be 0 or more, got {tolerance:g}.", "tolerance")
    ends = [(p.evaluate(0.0), p.evaluate(float(p.n_segments))) for p in parts]
    pts = np.array([e for pair in ends for e in pair])
    size = float(np.ptp(pts, axis=0).max()) or 1.0
    out: list[Path] = []
    gaps = []
    for k, part in enumerate(parts):
        if k:
            gap = float(np.linalg.norm(ends[k][0] - ends[k - 1][1]))
            if gap > tolerance * size:
                out.append(BezierPath.from_polyline(np.array([ends[k - 1][1], ends[k][0]])))
                gaps.append((k - 1, gap))
        out.append(part)
    return (out[0] if len(out) == 1 else CompositePath(out)), gaps
