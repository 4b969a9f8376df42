"""Continuity of a path at its joints, in the lecture's terms.

At each joint between two pieces (and the closing joint of a cyclic path) the two
sides are compared in the curve's own parameter (:attr:`~.path.Path.knot_widths`):

- ``gap``: the pieces do not meet;
- ``C0``: they meet (positional continuity) but the direction changes (a corner);
- ``G1``: the tangent direction is continuous but the speed jumps;
- ``C1``: the first derivative (tangent, velocity) is continuous;
- ``C2``: the second derivative (curvature, acceleration) is continuous too.
"""

from __future__ import annotations

import dataclasses

import numpy as np
from numpy.typing import NDArray

from ..checks import real_number
from ..errors import InvalidParameterError
from .path import Path

LEVELS = ("gap", "C0", "G1", "C1", "C2")


@dataclasses.dataclass(frozen=True)
class Joint:
    """Continuity at one joint.

    Attributes
    ----------
    index : int
        The joint's parameter ``u`` (joint ``i`` joins piece ``i - 1`` and piece ``i``;
        a cyclic path's closing joint is ``0``).
    level : str
        One of :data:`LEVELS`.
    angle : float
        Angle between the incoming and outgoing tangents, degrees.
    """

    index: int
    level: str
    angle: float


def joint_continuity(path: Path, rtol: float = 1e-6) -> list[Joint]:
    """Classify every joint of a path.

    Parameters
    ----------
    path : Path
    rtol : float
        Relative tolerance, in (0, 1): positions against the path's size,
        derivatives against their own magnitude.

    Returns
    -------
    list of Joint
        Interior joints in order, then the closing joint of a cyclic path.

    Raises
    ------
    InvalidParameterError
        ``path`` not a :class:`~.path.Path`, ``rtol`` not a number in (0, 1).
    """
    if not isinstance(path, Path):
        raise InvalidParameterError(f"`path` must be a Path, got {type(path).__name__}.", "path")
    rtol = real_number(rtol, "rtol")
    if not 0 < rtol < 1:
        raise InvalidParameterError(f"`rtol` must be between 0 and 1 (exclusive), got {rtol:g}.", "rtol")
    m = path.n_segments
    pairs = [(i - 1, i) for i in range(1, m)]
    if path.cyclic and m > 1:
        pairs.append((m - 1, 0))
    if not pairs:
        return []
    left = np.array([a for a, _ in pairs])
    right = np.array([b for _, b in pairs])
    w = path.knot_widths
    ones = np.ones(len(pairs))
    size = float(np.ptp(path.evaluate(np.linspace(0, m, 8 * m + 1)), axis=0).max()) or 1.0
    raw = [(path.evaluate_piece(left, ones, n), path.evaluate_piece(right, 0 * ones, n)) for n in range(4)]
    sides = [(a / w[left, None] ** n, b / w[right, None] ** n) for n, (a, b) in enumerate(raw)]
    joints = []
    for k in range(len(pairs)):
        (p0, p1), (d0, d1), (s0, s1) = ((a[k], b[k]) for a, b in sides[:3])
        n0, n1 = float(np.linalg.norm(d0)), float(np.linalg.norm(d1))
        arrive = _direction([a[k] for a, _ in raw[1:]], size, arriving=True)
        leave = _direction([b[k] for _, b in raw[1:]], size, arriving=False)
        if arrive is None or leave is None:
            angle = 0.0  # a piece that does not move at all: no direction to compare
        else:
            angle = float(np.degrees(np.arccos(np.clip(float(arrive @ leave), -1.0, 1.0))))
        if np.linalg.norm(p1 - p0) > rtol * size:
            level = "gap"
        elif angle >= np.degrees(np.sqrt(rtol)):
            # A corner, even where both first derivatives vanish (handles on the
            # knot) and so agree parametrically.
            level = "C0"
        elif not np.allclose(d0, d1, rtol=rtol, atol=rtol * max(n0, n1, 1e-300)):
            level = "G1"
        elif np.allclose(s0, s1, rtol=np.sqrt(rtol), atol=np.sqrt(rtol) * max(np.linalg.norm(s0), np.linalg.norm(s1), 1e-300)):
            level = "C2"
        else:
            level = "C1"
        joints.append(Joint(int(right[k]), level, angle))
    return joints


def _direction(
    derivatives: list[NDArray[np.float64]], size: float, arriving: bool, rtol: float = 1e-9
) -> NDArray[np.float64] | None:
    """Unit direction of travel through one side of a joint, shape (3,), or None.

    The first derivative that does not vanish gives it: where a handle sits on its
    knot the first derivative is zero and the curve leaves along the second (and
    arrives along minus the second) -- by Taylor,
    ``P(1) - P(1 - e) = e P1 - e^2/2 P2 + e^3/6 P3 - ...`` with ``Pk`` the k-th
    derivative.

    Parameters
    ----------
    derivatives : list of ndarray, shape (3,)
        First, second and third derivatives at the joint, per unit of the piece's
        local parameter ``t``.
    size : float
        Extent of the path; a derivative below ``rtol * size`` is zero.
    arriving : bool
        The side that ends at the joint (its even-order terms change sign).
    """
    for order, d in enumerate(derivatives, start=1):
        norm = float(np.linalg.norm(d))
        if norm > rtol * size:
            sign = -1.0 if (arriving and order % 2 == 0) else 1.0
            return sign * d / norm
    return None


def summary(joints: list[Joint]) -> str:
    """``"C2 at all 5 joints"``, or ``"C1 at 3 joints; C0 at joint 2 (34.5°)"``.

    Smooth levels are counted; corners and gaps are listed, since those are the
    joints a user will want to find.

    Raises
    ------
    InvalidParameterError
        ``joints`` not a list of :class:`Joint`.
    """
    if not isinstance(joints, (list, tuple)) or not all(isinstance(j, Joint) for j in joints):
        raise InvalidParameterError("`joints` must be a list of Joint (from joint_continuity).", "joints")
    if not joints:
        return "no joints (a single piece)"
    parts = []
    for level in reversed(LEVELS):
        js = [j for j in joints if j.level == level]
        if not js:
            continue
        if level in ("C0", "gap"):
            listed = ", ".join(f"{j.index}" + (f" ({j.angle:.1f}°)" if level == "C0" else "") for j in js[:5])
            more = f" and {len(js) - 5} more" if len(js) > 5 else ""
            parts.append(f"{level} at joint{'s' if len(js) > 1 else ''} {listed}{more}")
        elif len(js) == len(joints):
            parts.append(f"{level} at all {len(js)} joint{'s' if len(js) > 1 else ''}")
        else:
            parts.append(f"{level} at {len(js)} joint{'s' if len(js) > 1 else ''}")
    return "; ".join(parts)
