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
        Relative tolerance: positions against the path's size, derivatives against
        their own magnitude.

    Returns
    -------
    list of Joint
        Interior joints in order, then the closing joint of a cyclic path.
    """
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
    sides = []
    for n in range(3):
        a = path.evaluate_piece(left, ones, n) / w[left, None] ** n
        b = path.evaluate_piece(right, 0 * ones, n) / w[right, None] ** n
        sides.append((a, b))
    joints = []
    for k in range(len(pairs)):
        (p0, p1), (d0, d1), (s0, s1) = ((a[k], b[k]) for a, b in sides)
        n0, n1 = np.linalg.norm(d0), np.linalg.norm(d1)
        cos = float(np.dot(d0, d1) / (n0 * n1)) if n0 > 0 and n1 > 0 else 1.0
        angle = float(np.degrees(np.arccos(np.clip(cos, -1.0, 1.0))))
        if np.linalg.norm(p1 - p0) > rtol * size:
            level = "gap"
        elif not np.allclose(d0, d1, rtol=rtol, atol=rtol * max(n0, n1, 1e-300)):
            level = "G1" if angle < np.degrees(np.sqrt(rtol)) else "C0"
        elif np.allclose(s0, s1, rtol=np.sqrt(rtol), atol=np.sqrt(rtol) * max(np.linalg.norm(s0), np.linalg.norm(s1), 1e-300)):
            level = "C2"
        else:
            level = "C1"
        joints.append(Joint(int(right[k]), level, angle))
    return joints


def summary(joints: list[Joint]) -> str:
    """``"C2 at all 5 joints"``, or ``"C1 at 3 joints; C0 at joint 2 (34.5°)"``.

    Smooth levels are counted; corners and gaps are listed, since those are the
    joints a user will want to find.
    """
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
