"""Rotation-minimising frames by the double reflection method.

Wang, Jüttler, Zheng and Liu, "Computation of rotation minimizing frames", ACM
Transactions on Graphics 27(1), 2008.  From a frame ``(r_i, t_i)`` at ``x_i`` the next
one at ``x_{i+1}`` is got by reflecting in the plane bisecting ``x_i x_{i+1}``
(``v1 = x_{i+1} - x_i``), then in the plane that takes the reflected tangent onto
``t_{i+1}`` (``v2 = t_{i+1} - t_i^L``).  The error is O(h⁴) per unit length.

The method is a recurrence, but each step is a rotation that does not depend on the
frame it acts on: two reflections with unit normals ``a`` and ``b`` compose to the
rotation with quaternion ``(a·b, a × b)``.  So the frames at all nodes are the prefix
products of the step quaternions, computed in ``log₂ n`` vectorised rounds
(Hillis–Steele scan) instead of a Python loop.

The frame is computed once for the whole path on a fine grid uniform in arc length,
starting at ``s = 0`` with the up hint made orthogonal to the tangent, so it does not
depend on the timing; each sample then takes one more double-reflection step from the
node before it.  On a closed path the frame comes back twisted by an angle ``φ``
about the tangent (the path's total torsion); that twist is spread evenly over the
length so the frame closes.  Where a closed loop's frame starts (and the twist is
spread from) is its ``seam``, a fraction of the length from the path's start: 0 by
default; Blender's own minimum twist of a cyclic Bézier spline starts at its last
control point, which an adopted Follow Path rig says with it.

The ``rmf`` orientation (:func:`rmf_directions`) sends forward along the tangent and
up along ``r``, started from the up reference at the start of the path.
"""

from __future__ import annotations

import math

import numpy as np
from numpy.typing import NDArray

from ..arclength import ArcLength
from ..checks import MAX_COORDINATE, real_array, real_number, whole_number
from ..errors import InvalidParameterError
from ..messages import Message
from ..rotations.frames import perpendicular_to
from ..rotations.quaternion import multiply, rotate
from .context import OrientationContext, check_context
from .method import Directions, register
from .parameters import COMMON, Number
from .tangents import _path_tangents

#: Most grid nodes :func:`rmf_normals` takes.
MAX_NODES = 2**20


def _rows(value: object, name: str, width: int = 3, count: int | None = None) -> Array:
    """Finite rows (n, width), ``n == count`` when given, at most MAX_COORDINATE in size."""
    a = real_array(value, name, (width,), f"({'n' if count is None else count}, {width})", ndim=2)
    if count is not None and len(a) != count:
        raise InvalidParameterError(f"`{name}` must have {count} rows, got {len(a)}.", name)
    if a.size and max(a.max(), -a.min()) > MAX_COORDINATE:
        raise InvalidParameterError(f"`{name}` must be at most {MAX_COORDINATE:g} in size.", name)
    return a


def _unit_rows(value: object, name: str, count: int | None = None) -> Array:
    """Unit vectors (n, 3) (within 1e-9 of unit length)."""
    a = _rows(value, name, 3, count)
    if len(a) and not np.allclose(np.einsum("ij,ij->i", a, a), 1.0, rtol=0.0, atol=1e-9):
        raise InvalidParameterError(f"`{name}` must be unit vectors.", name)
    return a

Array = NDArray[np.float64]


def grid_size(n_segments: int) -> int:
    """Grid nodes for a path of ``n_segments`` pieces (a whole number >= 1): 32 per
    piece, 1025 to 65537."""
    m = whole_number(n_segments, "n_segments", 1)
    return int(min(65537, max(1025, 32 * m + 1)))


def _unit(v: Array) -> tuple[Array, Array]:
    n = np.linalg.norm(v, axis=-1)
    return v / np.where(n > 0, n, 1.0)[..., None], n


def _shortest_rotation(t0: Array, t1: Array, up: Array) -> Array:
    """Quaternions of the shortest rotations taking unit ``t0`` to ``t1``, (k, 4).

    A reversal (``t1 = -t0``) has no shortest rotation; it becomes a half-turn about
    ``up`` made orthogonal to ``t0`` (a U-turn that keeps the object upright).
    """
    half = np.concatenate([1.0 + np.einsum("ij,ij->i", t0, t1)[:, None], np.cross(t0, t1)], axis=1)
    norm = np.linalg.norm(half, axis=1)
    flat = norm < 1e-12
    if flat.any():
        axis = perpendicular_to(t0[flat], np.broadcast_to(up, t0[flat].shape))
        half[flat] = np.concatenate([np.zeros((int(flat.sum()), 1)), axis], axis=1)
        norm[flat] = 1.0
    return half / norm[:, None]


def step_quaternions(x: Array, t: Array, up: Array | None = None) -> Array:
    """Rotations of the double-reflection steps between consecutive nodes, (n-1, 4).

    Parameters
    ----------
    x : ndarray, shape (n, 3)
        Node positions.
    t : ndarray, shape (n, 3)
        Unit tangents at the nodes.
    up : ndarray, shape (3,), optional
        Axis of the half-turn where the path doubles back (default world +Z).

    Raises
    ------
    InvalidParameterError
        Arguments of other shapes, not finite, ``t`` not unit vectors; the message
        names the argument.
    """
    xs = _rows(x, "x")
    ts = _unit_rows(t, "t", len(xs))
    hint = np.array([0.0, 0.0, 1.0]) if up is None else real_array(up, "up", (3,), "(3,)", ndim=1)
    return _step_quaternions(xs, ts, hint)


def _step_quaternions(x: Array, t: Array, up_hint: Array) -> Array:
    """:func:`step_quaternions` of checked arguments."""
    v1 = np.diff(x, axis=0)
    a, c1 = _unit(v1)
    t0, t1 = t[:-1], t[1:]
    t_reflected = t0 - 2.0 * np.einsum("ij,ij->i", a, t0)[:, None] * a
    b, c2 = _unit(t1 - t_reflected)
    q = np.concatenate([np.einsum("ij,ij->i", a, b)[:, None], np.cross(a, b)], axis=1)
    # Coincident nodes (v1 = 0) or a tangent reversal (v2 = 0): the shortest rotation
    # taking t0 to t1 instead, (1 + t0·t1, t0 × t1) normalised.
    scale = np.linalg.norm(v1, axis=1).max(initial=0.0)
    bad = (c1 <= 1e-12 * max(scale, 1e-300)) | (c2 <= 1e-12)
    if bad.any():
        q[bad] = _shortest_rotation(t0[bad], t1[bad], up_hint)
    return q / np.linalg.norm(q, axis=1, keepdims=True)


def prefix_products(q: Array) -> Array:
    """``P_k = q_{k-1} ⋯ q_1 q_0`` for k = 0 .. n, shape (n + 1, 4); ``P_0`` is identity.

    Hillis–Steele scan: ``⌈log₂ n⌉`` rounds, each one vectorised product.

    Raises
    ------
    InvalidParameterError
        ``q`` not finite unit quaternions of shape (n, 4).
    """
    a = _rows(q, "q", 4)
    if len(a) and not np.allclose(np.einsum("ij,ij->i", a, a), 1.0, rtol=0.0, atol=1e-9):
        raise InvalidParameterError("`q` must be unit quaternions (w, x, y, z).", "q")
    return _prefix_products(a)


def _prefix_products(q: Array) -> Array:
    """:func:`prefix_products` of checked quaternions."""
    acc = q.copy()
    shift = 1
    while shift < len(acc):
        acc[shift:] = multiply(acc[shift:], acc[:-shift])
        acc[shift:] /= np.linalg.norm(acc[shift:], axis=1, keepdims=True)
        shift *= 2
    return np.concatenate([[[1.0, 0.0, 0.0, 0.0]], acc])


def reflect_step(x0: Array, t0: Array, r0: Array, x1: Array, t1: Array) -> Array:
    """One double-reflection step for each row: ``r1`` at ``(x1, t1)``, shape (F, 3).

    All arguments have shape (F, 3): positions ``x0``, ``x1``, unit tangents ``t0``,
    ``t1`` and the reference vector ``r0`` at ``x0``.

    Raises
    ------
    InvalidParameterError
        Arguments of other shapes, not finite, tangents not of unit length.
    """
    a = _rows(x0, "x0")
    f = len(a)
    return _reflect_step(a, _unit_rows(t0, "t0", f), _rows(r0, "r0", 3, f), _rows(x1, "x1", 3, f), _unit_rows(t1, "t1", f))


def _reflect_step(x0: Array, t0: Array, r0: Array, x1: Array, t1: Array) -> Array:
    """:func:`reflect_step` of checked arguments."""
    v1 = x1 - x0
    c1 = np.einsum("ij,ij->i", v1, v1)
    ok1 = c1 > 1e-300
    k1 = np.where(ok1, 2.0 / np.where(ok1, c1, 1.0), 0.0)[:, None]
    r_l = r0 - k1 * np.einsum("ij,ij->i", v1, r0)[:, None] * v1
    t_l = t0 - k1 * np.einsum("ij,ij->i", v1, t0)[:, None] * v1
    v2 = t1 - t_l
    c2 = np.einsum("ij,ij->i", v2, v2)
    ok2 = c2 > 1e-24
    k2 = np.where(ok2, 2.0 / np.where(ok2, c2, 1.0), 0.0)[:, None]
    r1 = r_l - k2 * np.einsum("ij,ij->i", v2, r_l)[:, None] * v2
    return perpendicular_to(t1, r1)


def rmf_normals(
    table: ArcLength,
    s: Array,
    positions: Array,
    tangents: Array,
    up_hint: Array,
    nodes: int | None = None,
    seam: float = 0.0,
) -> tuple[Array, float]:
    """The rotation-minimising reference vector ``r`` at samples along a path.

    Parameters
    ----------
    table : ArcLength
        The path's arc-length table (its ``path`` is evaluated on the grid).
    s : ndarray, shape (F,)
        Arc length of each sample, in [0, L].
    positions, tangents : ndarray, shape (F, 3)
        The samples' positions and unit tangents.
    up_hint : ndarray, shape (3,)
        ``r`` at the start (``s = 0``, or the seam) is this made orthogonal to the
        tangent there.
    nodes : int, optional
        Grid nodes, 2 to :data:`MAX_NODES` (default :func:`grid_size`).
    seam : float
        On a closed path, where the frame starts and its closing twist is spread from,
        as a fraction of the length in [0, 1); ignored on an open path.

    Returns
    -------
    r : ndarray, shape (F, 3)
        Unit vectors orthogonal to ``tangents``: the frame's up.
    closing_twist : float
        For a closed path, the twist (radians) spread over the loop; else 0.
        Where the path doubles back on itself the frame makes a half-turn about the
        up hint (a U-turn that stays upright).

    Raises
    ------
    InvalidParameterError
        ``table`` not an :class:`~..arclength.ArcLength`, arrays of other shapes or not
        finite, tangents not of unit length, a zero ``up_hint``, ``nodes`` out of range,
        ``seam`` outside [0, 1).
    """
    if not isinstance(table, ArcLength):
        raise InvalidParameterError(f"`table` must be an ArcLength, got {type(table).__name__}.", "table")
    arc = real_array(s, "s", ndim=1, expected="(F,)")
    f = len(arc)
    hint = real_array(up_hint, "up_hint", (3,), "(3,)", ndim=1)
    if not np.any(hint):
        raise InvalidParameterError("`up_hint` must be a non-zero direction.", "up_hint")
    count = None if nodes is None else whole_number(nodes, "nodes", 2, MAX_NODES)
    where = real_number(seam, "seam")
    if not 0.0 <= where < 1.0:
        raise InvalidParameterError(f"`seam` must be a fraction of the length in [0, 1), got {where:g}.", "seam")
    rows = _rows(positions, "positions", 3, f)
    return _rmf_normals(table, arc, rows, _unit_rows(tangents, "tangents", f), hint, count, where)


def _rmf_normals(
    table: ArcLength, s: Array, positions: Array, tangents: Array, up_hint: Array, nodes: int | None,
    seam: float = 0.0,
) -> tuple[Array, float]:
    """:func:`rmf_normals` of checked arguments."""
    path = table.path
    length = table.length
    n = nodes or grid_size(path.n_segments)
    # The grid runs from the seam once round a closed path (from the start otherwise),
    # in distance ``d`` from the seam; ``s_grid`` is where that is from the path's start.
    start = seam * length if path.cyclic else 0.0
    s_grid = start + np.linspace(0.0, length, n)
    s_grid = np.where(s_grid > length, s_grid - length, s_grid)
    u_grid = table.u_of_s(s_grid)
    x_grid = path.evaluate(u_grid)
    t_grid, _ = _path_tangents(path, u_grid, length)
    hint = up_hint
    r_start = perpendicular_to(t_grid[:1], hint[None, :])[0]
    rotations = _prefix_products(_step_quaternions(x_grid, t_grid, hint))
    r_grid = perpendicular_to(t_grid, rotate(rotations, r_start))

    twist = 0.0
    if path.cyclic:
        t0 = t_grid[0]
        # Carry the end frame through the seam (a corner there, on a closed polygon)
        # before comparing it with the start frame about the start tangent.
        through = _shortest_rotation(t_grid[-1:], t0[None, :], hint)
        r_end = perpendicular_to(t0[None, :], rotate(through, r_grid[-1:]))[0]
        twist = math.atan2(float(np.dot(np.cross(r_start, r_end), t0)), float(np.dot(r_start, r_end)))
        if abs(twist) < 1e-9:
            twist = 0.0  # rounding, not torsion

    h = length / (n - 1)
    d = s - start
    d = np.where(d < 0, d + length, d)
    k = np.clip(np.floor(d / h).astype(np.intp), 0, n - 2)
    r = _reflect_step(x_grid[k], t_grid[k], r_grid[k], positions, tangents)
    if twist:
        # Undo the fraction of the closing twist accumulated so far, about the tangent.
        angle = -twist * (d / length)
        c, sn = np.cos(angle)[:, None], np.sin(angle)[:, None]
        r = c * r + sn * np.cross(tangents, r)
        r = perpendicular_to(tangents, r)
    return r, twist


def rmf_directions(context: OrientationContext) -> Directions:
    """Forward along the tangent, up the rotation-minimising ``r`` (F, 3), at F samples.

    ``r`` starts from the up reference at the sample nearest the start (a moving up
    reference is read there only), or on a closed path nearest its ``seam``; a closed
    path's closing twist is reported.
    """
    context = check_context(context)
    up_ref, s = context.up, context.s
    length = context.table.length
    seam = context.spec.seam * length if context.table.path.cyclic else 0.0
    hint = up_ref if up_ref.ndim == 1 else up_ref[int(np.argmin(np.mod(s - seam, length)))]
    up, twist = _rmf_normals(context.table, s, context.positions, context.tangent, hint, None, context.spec.seam)
    if twist:
        context.messages.append(Message.info(
            f"The closed path twists the rotation-minimising frame by {np.degrees(twist):.3g}° per loop; the "
            "twist is spread evenly so the frame closes."
        ))
    return Directions(context.tangent, up)


register(
    "rmf", rmf_directions,
    COMMON + (Number("seam", float, "closed paths: where the frame starts from the up reference and its closing "
                                    "twist is spread from, a fraction of the length from the path's start (default 0)"),),
    "rotation-minimising frame (double reflection): no spin about the tangent",
)
